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
from shapely.geometry import Point, Polygon
from shapely.geometry.base import BaseGeometry

from vimiqp.errors import GeometryError
from vimiqp.geometry.cfree import cfree_from_parts, cspace_parts, slice_angles
from vimiqp.geometry.regions import convex_pieces
from vimiqp.options import PlannerOptions
from vimiqp.scenario import Pose, Scenario

log = logging.getLogger(__name__)

SHARED_LENGTH = 1e-9  # m: a shared boundary shorter than this (a corner) is no edge
SHARED_AREA = 1e-12  # m^2: an overlap smaller than this is no edge across slices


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


def build_roadmap(scenario: Scenario, options: PlannerOptions) -> Roadmap:
    """Slice C-free, cut the slices into convex regions, link them, locate start and goal.

    Raises GeometryError if the start or goal position is in no region of its own slice.
    """
    parts = cspace_parts(scenario)
    slices: list[Slice] = []
    regions: list[Region] = []
    for k, theta in enumerate(slice_angles(scenario, options)):
        free = cfree_from_parts(parts, theta)
        first = len(regions)
        for polygon in convex_pieces(free):
            c = polygon.centroid
            regions.append(Region(len(regions), k, theta, polygon, (c.x, c.y)))
        slices.append(Slice(k, theta, free, tuple(range(first, len(regions)))))
    edges = sorted(set(_edges_within(slices, regions)) | set(_edges_across(slices, regions)))
    tol = options.touch_tolerance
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
        raise GeometryError(f"{what} pose {pose.text()}: no slice at its orientation")
    point = Point(pose.x, pose.y)
    best: tuple[float, int] | None = None
    for i in own[0].regions:
        polygon = regions[i].polygon
        outside = polygon.distance(point)
        margin = -outside if outside > 0 else polygon.exterior.distance(point)
        if outside <= tolerance and (best is None or margin > best[0]):
            best = (margin, i)
    if best is None:
        raise GeometryError(f"{what} pose {pose.text()} is in no region of the C-free slice at "
                            f"{math.degrees(pose.theta):.6g} deg (it penetrates the "
                            "environment or lies outside it)")
    return best[1]


