"""The values of the roadmap's regions (paper Sec. IV-A.2): value iteration on the Bellman
equation ``V(N_i) = min_j d(i, j) + V(N_j)``, ``V(goal) = 0``, and the order in which the
forward search tries a region's successors. Values are metres (the region distance of
``vimiqp.roadmap.graph``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from vimiqp.roadmap.graph import Roadmap, region_distance

__all__ = ["RoadmapValues", "best_region_path", "edge_value", "successors_by_value",
           "value_iteration"]

VALUE_TOLERANCE = 1e-12  # m: value iteration stops when no value drops by more


@dataclass(frozen=True)
class RoadmapValues:
    """Result of value iteration: V(N_i) = min_k V(E_ik), in metres."""

    node_value: np.ndarray  # 0 at the goal region; inf if the goal is unreachable
    iterations: int  # Bellman sweeps, the last one confirming convergence (paper: N_VI)
    reachable: bool  # the start can reach the goal
    message: str  # if not reachable: the slices of the start and goal components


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


def slice_neighbours(roadmap: Roadmap, i: int, j: int,
                     exclude: frozenset[int] | set[int] = frozenset()) -> tuple[int, ...]:
    """The neighbours of N_i in N_j's slice other than j and not in ``exclude``, by index:
    where a pivot of the edge i -> j may end instead of N_j (its end is set by the turn)."""
    slice_index = roadmap.regions[j].slice_index
    return tuple(k for k in roadmap.neighbours[i] if k != j and k not in exclude
                 and roadmap.regions[k].slice_index == slice_index)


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
