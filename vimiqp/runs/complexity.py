"""The complexity analysis of the paper's Fig. 9: intermediate goals along a path, the SE(2)
distances they are compared by, and line fits of the planner's counters against them.

``vimiqp.bench`` builds and runs the jobs of these goals and re-exports every public name
here; this module imports nothing of ``vimiqp.bench`` (the runs it summarises are read
through ``GoalRun``, which ``vimiqp.bench.RunRecord`` satisfies). Lengths in m, angles in
rad. Nothing here prints.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from vimiqp.scenario import Scenario

COUNTERS = ("value_iterations", "nodes_explored", "cto_calls")  # Fig. 9: N_VI, N_N, N_MIP
LINEAR_R2 = 0.8  # a fit this good (on >= 3 solved goals) counts as "grows linearly"
Pose3 = tuple[float, float, float]


class GoalRun(Protocol):
    """What the Fig. 9 summary reads of one run (``vimiqp.bench.RunRecord`` is one), besides
    the ``COUNTERS``, which it reads by name."""

    @property
    def goal(self) -> Pose3 | None: ...
    @property
    def distance(self) -> float | None: ...
    @property
    def path_distance(self) -> float | None: ...
    @property
    def status(self) -> str: ...
    @property
    def success(self) -> bool: ...
    @property
    def planning_time_s(self) -> float | None: ...


@dataclass(frozen=True)
class LineFit:
    """Least-squares line y = slope * x + intercept over ``n`` points; r2 None if y is constant."""

    slope: float
    intercept: float
    r2: float | None
    n: int


def se2_distance(a: Sequence[float], b: Sequence[float], rotation_scale: float) -> float:
    """The roadmap's metric (m): translation plus ``rotation_scale`` (m/rad) x |dtheta|."""
    return math.hypot(b[0] - a[0], b[1] - a[1]) + rotation_scale * abs(b[2] - a[2])


def fit_line(x: Sequence[float], y: Sequence[float]) -> LineFit | None:
    """Least-squares line through (x, y); None with fewer than 2 distinct x."""
    xs, ys = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if len(xs) < 2 or np.ptp(xs) == 0:
        return None
    if np.ptp(ys) == 0:  # a constant counter: exactly flat (polyfit leaves 1e-15 noise)
        return LineFit(0.0, float(ys[0]), None, len(xs))
    slope, intercept = np.polyfit(xs, ys, 1)
    residual = float(np.sum((ys - (slope * xs + intercept)) ** 2))
    total = float(np.sum((ys - ys.mean()) ** 2))
    r2 = None if total == 0 else 1.0 - residual / total
    return LineFit(float(slope), float(intercept), r2, len(xs))


def goals_along(scenario: Scenario, path: Sequence[Sequence[float]], count: int
                ) -> tuple[Pose3, ...]:
    """``count`` poses spread evenly by SE(2) arc length along the polyline ``path`` of
    poses (start excluded, its last pose last), each free of the environment: a sample in
    collision is replaced by the nearest free vertex of the path not yet chosen."""
    return tuple(pose for pose, _ in goals_with_arc(scenario, path, count))


def goals_with_arc(scenario: Scenario, path: Sequence[Sequence[float]], count: int
                   ) -> tuple[tuple[Pose3, float], ...]:
    """The goals of ``goals_along``, each with its SE(2) arc length (m) along ``path``:
    a task that turns away and back (the corridor) brings late goals closer to the start
    than early ones, so effort is also compared against how far along the path they are."""
    from vimiqp.geometry.collision import free_space, pose_is_free

    pts = np.asarray(path, dtype=float).reshape(-1, 3)
    rho = scenario.object.radius_of_gyration
    arc = np.concatenate([[0.0], np.cumsum([se2_distance(pts[k], pts[k + 1], rho)
                                            for k in range(len(pts) - 1)])])
    free, tol = free_space(scenario.environment), scenario.planner.touch_tolerance

    def ok(pose: Pose3, chosen: list[Pose3]) -> bool:
        return pose not in chosen and pose_is_free(free, scenario.object, pose, tol)

    chosen: list[Pose3] = []
    arcs: list[float] = []
    for k in range(1, count + 1):
        s = arc[-1] * k / count
        pose: Pose3 | None = _pose([np.interp(s, arc, pts[:, i]) for i in range(3)])
        if pose is None or not ok(pose, chosen):
            nearest = sorted(range(1, len(pts)), key=lambda v: abs(arc[v] - s))
            vertex = next((v for v in nearest if ok(_pose(pts[v]), chosen)), None)
            pose, s = (None, s) if vertex is None else (_pose(pts[vertex]), arc[vertex])
        if pose is not None:
            chosen.append(pose)
            arcs.append(float(s))
    return tuple(zip(chosen, arcs, strict=True))


def _pose(values: Sequence[float]) -> Pose3:
    return (float(values[0]), float(values[1]), float(values[2]))


def roadmap_path_poses(scenario: Scenario) -> tuple[Pose3, ...]:
    """Start, the centres of the regions on the roadmap's best region path at their slice
    angles, then the goal (m, m, rad); () if the goal is unreachable."""
    from vimiqp.roadmap import best_region_path, build_roadmap, value_iteration

    roadmap = build_roadmap(scenario, scenario.planner)
    path = best_region_path(roadmap, value_iteration(roadmap))
    if not path:
        return ()
    centres = [_pose((*roadmap.regions[i].centre, roadmap.regions[i].theta)) for i in path]
    return (scenario.start.as_tuple(), *centres, scenario.goal.as_tuple())


def complexity_summary(records: Sequence[GoalRun], source: str) -> dict[str, Any]:
    """Fig. 9: each counter against the goal's SE(2) distance from the start (the paper's
    axis; ``fits``) and, when known, against its distance along the path
    (``fits_along_path``): a line fitted over the successful goals (all goals when fewer
    than 3 succeed), its slope (per metre) and R^2."""
    points = sorted((r for r in records if r.distance is not None),
                    key=lambda r: r.distance or 0.0)
    good = [r for r in points if r.success]
    basis = good if len(good) >= 3 else points
    along = all(r.path_distance is not None for r in basis)
    return {"goal_source": source, "goals": len(points), "successes": len(good),
            "fitted_on": "successful goals" if basis is good else "all goals (< 3 succeeded)",
            "linear_r2_threshold": LINEAR_R2, "fits": _fits(basis, "distance", len(good)),
            "fits_along_path": _fits(basis, "path_distance", len(good)) if along else None,
            "points": [{"goal": r.goal, "distance": r.distance,
                        "path_distance": r.path_distance, "status": r.status,
                        "success": r.success, "time_s": r.planning_time_s,
                        **{c: getattr(r, c) for c in COUNTERS}} for r in points]}


def _fits(basis: Sequence[GoalRun], axis: str, successes: int) -> dict[str, Any]:
    fits: dict[str, Any] = {}
    for name in (*COUNTERS, "planning_time_s"):
        fit = fit_line([getattr(r, axis) or 0.0 for r in basis],
                       [float(getattr(r, name) or 0.0) for r in basis])
        fits[name] = None if fit is None else dataclasses.asdict(fit) | {
            "linear": fit.r2 is not None and fit.r2 >= LINEAR_R2 and successes >= 3}
    return fits
