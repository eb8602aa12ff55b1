"""The high level of VI-MIQP (paper Sec. IV-A): the roadmap of convex C-free regions and
the value of every region (value iteration on the Bellman equation).

Nodes are convex regions of C-free slices (body-origin positions, metres, world frame, at
a fixed orientation in radians). Edges join regions of one slice that share a boundary
segment of positive length, and regions of adjacent slices whose overlap has positive
area; there is no wrap-around between the first and the last slice (-90 and +90 degrees
are different poses of a non-symmetric object).

The distance between two regions is the distance between their centres plus
``rotation_scale * |dtheta|`` with ``rotation_scale`` the object's radius of gyration: the
arc length a typical material point travels. The authors' metric dropped rotation by a
typo (original-implementation.md §2); see docs/design.md, "High level".
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import shapely
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from shapely.geometry import Point, Polygon
from shapely.geometry.base import BaseGeometry

from vimiqp.errors import GeometryError
from vimiqp.geometry.cfree import cfree_from_parts, cspace_parts, slice_angles
from vimiqp.geometry.regions import convex_pieces
from vimiqp.scenario import Pose, Scenario

log = logging.getLogger(__name__)

SHARED_LENGTH = 1e-9  # m: a shared boundary shorter than this (a corner) is no edge
SHARED_AREA = 1e-12  # m^2: an overlap smaller than this is no edge across slices
VALUE_TOLERANCE = 1e-12  # m: value iteration stops when no value drops by more


@dataclass(frozen=True)
class Region:
    """A node of the roadmap: one convex piece of one C-free slice."""

    index: int
    slice_index: int
    theta: float  # radians
    polygon: Polygon  # convex, CCW, body-origin positions (m), world frame
    centre: tuple[float, float]  # area centroid of the polygon (m)


@dataclass(frozen=True)
class Slice:
    """C-free at one orientation and the regions it was cut into."""

    index: int
    theta: float  # radians
    free: BaseGeometry  # C-free at theta
    regions: tuple[int, ...]


@dataclass(frozen=True)
class Roadmap:
    """The graph of regions (paper: G, E) with the start and goal nodes located."""

    slices: tuple[Slice, ...]  # sorted by theta
    regions: tuple[Region, ...]
    edges: tuple[tuple[int, int], ...]  # undirected, i < j
    neighbours: tuple[tuple[int, ...], ...]  # per region, sorted
    start_region: int
    goal_region: int
    rotation_scale: float  # metres per radian used by the distance


@dataclass(frozen=True)
class RoadmapValues:
    """Result of value iteration: V(N_i) = min_k V(E_ik), in metres."""

    node_value: np.ndarray  # 0 at the goal region; inf if the goal is unreachable
    iterations: int  # Bellman sweeps, the last one confirming convergence (paper: N_VI)
    reachable: bool  # the start can reach the goal
    message: str  # if not reachable: the slices of the start and goal components


def build_roadmap(scenario: Scenario) -> Roadmap:
    """Slice C-free, cut the slices into convex regions, link them, locate start and goal.

    Raises GeometryError if the start or goal position is in no region of its own slice.
    """
    parts = cspace_parts(scenario)
    slices: list[Slice] = []
    regions: list[Region] = []
    for k, theta in enumerate(slice_angles(scenario)):
        free = cfree_from_parts(parts, theta)
        first = len(regions)
        for polygon in convex_pieces(free):
            c = polygon.centroid
            regions.append(Region(len(regions), k, theta, polygon, (c.x, c.y)))
        slices.append(Slice(k, theta, free, tuple(range(first, len(regions)))))
    edges = sorted(set(_edges_within(slices, regions)) | set(_edges_across(slices, regions)))
    tol = scenario.planner.touch_tolerance
    roadmap = Roadmap(
        slices=tuple(slices), regions=tuple(regions), edges=tuple(edges),
        neighbours=_neighbour_lists(len(regions), edges),
        start_region=_locate(scenario.start, slices, regions, "start", tol),
        goal_region=_locate(scenario.goal, slices, regions, "goal", tol),
        rotation_scale=scenario.object.radius_of_gyration)
    log.debug("roadmap: %d slices, %d regions, %d edges", len(slices), len(regions), len(edges))
    return roadmap


def region_distance(a: Region, b: Region, rotation_scale: float) -> float:
    """Normalised SE(2) distance between region centres (m): translation plus
    ``rotation_scale`` (m/rad) times the change of orientation."""
    dx, dy = b.centre[0] - a.centre[0], b.centre[1] - a.centre[1]
    return math.hypot(dx, dy) + rotation_scale * abs(b.theta - a.theta)


def _edges_within(slices: Sequence[Slice], regions: Sequence[Region]) -> list[tuple[int, int]]:
    """Pairs of regions of one slice sharing a boundary segment longer than 1e-9 m."""
    out: list[tuple[int, int]] = []
    for s in slices:
        polys = np.array([regions[i].polygon for i in s.regions], dtype=object)
        if len(polys) < 2:
            continue
        left, right = shapely.STRtree(polys).query(polys, predicate="intersects")
        keep = left < right
        left, right = left[keep], right[keep]
        shared = shapely.length(shapely.intersection(polys[left], polys[right]))
        out += [(s.regions[a], s.regions[b]) for a, b, n in zip(left, right, shared, strict=True)
                if n > SHARED_LENGTH]
    return out


def _edges_across(slices: Sequence[Slice], regions: Sequence[Region]) -> list[tuple[int, int]]:
    """Pairs of regions of adjacent slices (no wrap-around) overlapping by > 1e-12 m^2."""
    out: list[tuple[int, int]] = []
    for lower, upper in zip(slices, slices[1:], strict=False):
        if not lower.regions or not upper.regions:
            continue
        a = np.array([regions[i].polygon for i in lower.regions], dtype=object)
        b = np.array([regions[i].polygon for i in upper.regions], dtype=object)
        ia, ib = shapely.STRtree(b).query(a, predicate="intersects")
        overlap = shapely.area(shapely.intersection(a[ia], b[ib]))
        out += [(lower.regions[i], upper.regions[j]) for i, j, area in zip(ia, ib, overlap,
                                                                           strict=True)
                if area > SHARED_AREA]
    return out


def _neighbour_lists(n: int, edges: Sequence[tuple[int, int]]) -> tuple[tuple[int, ...], ...]:
    lists: list[list[int]] = [[] for _ in range(n)]
    for i, j in edges:
        lists[i].append(j)
        lists[j].append(i)
    return tuple(tuple(sorted(x)) for x in lists)


def _locate(pose: Pose, slices: Sequence[Slice], regions: Sequence[Region], what: str,
            tolerance: float) -> int:
    """The region of the pose's own slice containing its position (closed, +-tolerance m);
    if several, the one containing it with the largest margin, ties by index."""
    own = [s for s in slices if s.theta == pose.theta]
    if not own:  # slice_angles always adds it; this guards hand-made roadmaps
        raise GeometryError(f"{what} pose {_fmt(pose)}: no slice at its orientation")
    point = Point(pose.x, pose.y)
    best: tuple[float, int] | None = None
    for i in own[0].regions:
        polygon = regions[i].polygon
        outside = polygon.distance(point)
        margin = -outside if outside > 0 else polygon.exterior.distance(point)
        if outside <= tolerance and (best is None or margin > best[0]):
            best = (margin, i)
    if best is None:
        raise GeometryError(f"{what} pose {_fmt(pose)} is in no region of the C-free slice at "
                            f"{math.degrees(pose.theta):.6g} deg (it penetrates the "
                            "environment or lies outside it)")
    return best[1]


def _fmt(pose: Pose) -> str:
    return f"({pose.x:.6g} m, {pose.y:.6g} m, {math.degrees(pose.theta):.6g} deg)"


def value_iteration(roadmap: Roadmap) -> RoadmapValues:
    """Bellman sweeps V(i) <- min_j d(i, j) + V(j), V(goal) = 0, until no value drops.

    Jacobi sweeps vectorised over both directions of every edge; values start at inf and
    only decrease, and ``inf + d`` stays inf, so no inf - inf (NaN) ever appears.
    """
    n = len(roadmap.regions)
    i, j, d = _directed_edges(roadmap)
    value = np.full(n, np.inf)
    value[roadmap.goal_region] = 0.0
    iterations = 0
    while True:
        iterations += 1
        new = value.copy()
        np.minimum.at(new, i, d + value[j])
        new[roadmap.goal_region] = 0.0
        changed = bool(np.any(new < value - VALUE_TOLERANCE))
        value = new
        if not changed or iterations > n + 1:  # n sweeps suffice for shortest paths
            break
    reachable = bool(np.isfinite(value[roadmap.start_region]))
    message = "" if reachable else _unreachable_message(roadmap)
    return RoadmapValues(node_value=value, iterations=iterations, reachable=reachable,
                         message=message)


def _directed_edges(roadmap: Roadmap) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Both directions of every edge as index arrays, with their distances (m)."""
    e = np.array(roadmap.edges, dtype=int).reshape(-1, 2)
    regions, scale = roadmap.regions, roadmap.rotation_scale
    d = np.array([region_distance(regions[a], regions[b], scale) for a, b in e], dtype=float)
    return (np.concatenate([e[:, 0], e[:, 1]]), np.concatenate([e[:, 1], e[:, 0]]),
            np.concatenate([d, d]))


def _unreachable_message(roadmap: Roadmap) -> str:
    n = len(roadmap.regions)
    e = np.array(roadmap.edges, dtype=int).reshape(-1, 2)
    graph = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)

    def slices_of(region: int) -> str:
        members = np.flatnonzero(label == label[region])
        ks = sorted({roadmap.regions[int(m)].slice_index for m in members})
        return ", ".join(f"{math.degrees(roadmap.slices[k].theta):.4g}" for k in ks)

    return (f"the start's component (slices {slices_of(roadmap.start_region)} deg) and the "
            f"goal's component (slices {slices_of(roadmap.goal_region)} deg) are disjoint: "
            "no sequence of slices connects them")


def edge_value(roadmap: Roadmap, values: RoadmapValues, i: int, j: int) -> float:
    """V(E_ij) = d(i, j) + V(N_j) in metres (inf if N_j cannot reach the goal)."""
    regions = roadmap.regions
    return region_distance(regions[i], regions[j], roadmap.rotation_scale) + float(
        values.node_value[j])


def successors_by_value(roadmap: Roadmap, values: RoadmapValues, i: int,
                        exclude: frozenset[int] = frozenset()) -> tuple[int, ...]:
    """Every finite-valued neighbour of N_i not in ``exclude``, by increasing V(E_ij),
    ties by index (the paper's argmin, extended to a full order for backtracking)."""
    scored = [(edge_value(roadmap, values, i, j), j) for j in roadmap.neighbours[i]
              if j not in exclude]
    return tuple(j for v, j in sorted(scored) if math.isfinite(v))


def best_region_path(roadmap: Roadmap, values: RoadmapValues) -> tuple[int, ...]:
    """Greedy descent of the values from the start region to the goal; () if unreachable."""
    if not values.reachable:
        return ()
    path = [roadmap.start_region]
    while path[-1] != roadmap.goal_region:
        options = successors_by_value(roadmap, values, path[-1], frozenset(path))
        if not options:  # cannot happen with converged values; guard against a loop
            return ()
        path.append(options[0])
    return tuple(path)
