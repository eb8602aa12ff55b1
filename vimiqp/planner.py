"""VI-MIQP (paper Algorithm 2): the forward pass over the valued roadmap with
backtracking, sampling object motions (Sec. IV-B) and checking each with the contact
optimisation (Sec. IV-C).

The search is a pure function with local state: nothing is written onto the roadmap.
Infeasible and time-limit are results (the plan's status), never exceptions.
"""

from __future__ import annotations

import logging
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from shapely.geometry import Point

from vimiqp.contact import CtoResult, build_problem, solve_cto
from vimiqp.geometry.collision import free_space
from vimiqp.motion import (
    Motion,
    Pose3,
    build_motion,
    contact_vertices,
    pivot_motion,
    sample_target,
    sample_via,
    vertex_supports,
)
from vimiqp.options import PlannerOptions
from vimiqp.planfile import Plan
from vimiqp.roadmap import (
    Region,
    Roadmap,
    RoadmapValues,
    build_roadmap,
    successors_by_value,
    value_iteration,
)
from vimiqp.scenario import Scenario
from vimiqp.trajectory import Trajectory, plan_from_trajectory

log = logging.getLogger(__name__)
Progress = Callable[[dict[str, Any]], None]


class _OutOfTime(Exception):
    """Raised inside the search when the time limit is reached (caught in ``plan``)."""


@dataclass
class _Frame:
    """One node of the forward pass: its region and the trajectory length on arrival."""

    region: int
    length: int
    tried: set[int] = field(default_factory=set)


@dataclass
class _Search:
    """Mutable bookkeeping of one search (local to ``plan``)."""

    scenario: Scenario
    options: PlannerOptions
    roadmap: Roadmap
    values: RoadmapValues
    rng: np.random.Generator
    deadline: float
    progress: Progress | None
    free: Any = None
    trajectory: Trajectory = field(default_factory=Trajectory)
    # Failed edges, keyed by the region path that reached them: an edge that failed from
    # one arrival (pose, contacts) may work from another, so it is only dead on that path.
    dead: set[tuple[tuple[int, ...], int]] = field(default_factory=set)
    failures: Counter[str] = field(default_factory=Counter)
    cto_calls: int = 0
    cto_build: float = 0.0
    cto_solve: float = 0.0
    motion_time: float = 0.0
    nodes_explored: int = 0
    edges_tried: int = 0
    samples_tried: int = 0
    final: CtoResult | None = None

    def remaining(self) -> float:
        left = self.deadline - time.perf_counter()
        if left <= 0:
            raise _OutOfTime
        return left


def plan(scenario: Scenario, options: PlannerOptions | None = None,
         rng: np.random.Generator | None = None, progress: Progress | None = None) -> Plan:
    """Plan ``scenario``; the plan's status says solved, no_path, infeasible or timeout."""
    options = options or scenario.planner
    rng = rng if rng is not None else np.random.default_rng(options.seed)
    start = time.perf_counter()
    roadmap = build_roadmap(scenario)
    values = value_iteration(roadmap)
    roadmap_time = time.perf_counter() - start
    stats: dict[str, Any] = {"roadmap_nodes": len(roadmap.regions),
                             "roadmap_edges": len(roadmap.edges),
                             "value_iterations": values.iterations, "seed": options.seed,
                             "roadmap_time_s": roadmap_time}
    if not values.reachable:
        stats["planning_time_s"] = time.perf_counter() - start
        return plan_from_trajectory(scenario, None, "no_path", "roadmap: " + values.message,
                                    stats, ())
    search = _Search(scenario, options, roadmap, values, rng,
                     start + options.time_limit, progress, free=free_space(scenario.environment))
    search.trajectory.extend(np.array([scenario.start.as_tuple()]))
    status, message, path = _run(search)
    stats.update(_search_stats(search, time.perf_counter() - start))
    return plan_from_trajectory(scenario, search.trajectory, status, message, stats, path)


def plan_contacts(scenario: Scenario, legs: list[np.ndarray],
                  options: PlannerOptions | None = None, final_cost: bool = True) -> Plan:
    """Contacts for a given object motion: the contact level alone, for a user who knows
    how the object should move. ``legs`` are consecutive pieces of the trajectory (K x 3
    poses each, world frame, metres and radians, the start pose excluded), each checked
    as the search checks one sampled motion (incremental windows and chunks); the last
    one gets the final cost unless ``final_cost`` is False. The plan is solved, or
    infeasible at the first leg that fails, or timeout."""
    options = options or scenario.planner
    start = time.perf_counter()
    roadmap = build_roadmap(scenario)  # unused by the contact level; _Search carries it
    search = _Search(scenario, options, roadmap, value_iteration(roadmap),
                     np.random.default_rng(options.seed), start + options.time_limit, None,
                     free=free_space(scenario.environment))
    search.trajectory.extend(np.array([scenario.start.as_tuple()]))
    status, message = "solved", ""
    try:
        for k, leg in enumerate(legs):
            length = len(search.trajectory)
            search.trajectory.extend(np.asarray(leg, dtype=float).reshape(-1, 3))
            if not _check_contacts(search, length, goal=final_cost and k == len(legs) - 1):
                status, message = "infeasible", f"leg {k} (steps {length}..) has no contacts"
                break
    except _OutOfTime:
        status, message = "timeout", f"time limit of {options.time_limit:g} s reached"
    stats = _search_stats(search, time.perf_counter() - start)
    return plan_from_trajectory(scenario, search.trajectory, status, message, stats, ())


def _run(search: _Search) -> tuple[str, str, tuple[int, ...]]:
    """The forward pass; returns (status, message, region path)."""
    stack = [_Frame(search.roadmap.start_region, 1)]
    try:
        while stack:
            frame = stack[-1]
            search.nodes_explored += 1
            if frame.region == search.roadmap.goal_region and _reach_goal(search, frame):
                return "solved", "", tuple(f.region for f in stack)
            nxt = _expand(search, stack)
            if nxt is None:
                _backtrack(search, stack)
            else:
                stack.append(nxt)
    except _OutOfTime:
        return "timeout", f"time limit of {search.options.time_limit:g} s reached; " + \
            _explored(search), tuple(f.region for f in stack)
    return "infeasible", "every edge out of the start region failed; " + _explored(search), ()


def _explored(search: _Search) -> str:
    reasons = ", ".join(f"{k}: {v}" for k, v in sorted(search.failures.items())) or "none"
    return (f"tried {search.edges_tried} edges and {search.samples_tried} sampled motions "
            f"(rejected by {reasons})")


def _expand(search: _Search, stack: list[_Frame]) -> _Frame | None:
    """Try the successors of the top region by increasing value; the first that gets a
    feasible motion becomes the next frame."""
    frame = stack[-1]
    on_path = frozenset(f.region for f in stack)
    path = tuple(f.region for f in stack)
    successors = list(successors_by_value(search.roadmap, search.values, frame.region,
                                          on_path | frame.tried))
    if search.options.successor_order == "random":  # ablation: no value-iteration guidance
        search.rng.shuffle(successors)
    for j in successors:
        frame.tried.add(j)
        if (path, j) in search.dead:
            continue
        search.edges_tried += 1
        if _try_edge(search, frame.region, j, goal=False):
            return _Frame(j, len(search.trajectory))
        search.dead.add((path, j))  # V(E_ij) = inf (Sec. IV-A.3), for this path
        log.debug("edge %d -> %d failed", frame.region, j)
    return None


def _backtrack(search: _Search, stack: list[_Frame]) -> None:
    """Pop the region and its motion; the parent goes on with its other successors."""
    frame = stack.pop()
    if stack:
        search.dead.add((tuple(f.region for f in stack), frame.region))
        search.trajectory.truncate(stack[-1].length)
    log.debug("backtrack from region %d", frame.region)


def _reach_goal(search: _Search, frame: _Frame) -> bool:
    """The final motion to the exact goal pose, with the quadratic cost."""
    return _try_edge(search, frame.region, frame.region, goal=True)


def _try_edge(search: _Search, i: int, j: int, goal: bool) -> bool:
    """Sample motions from the current pose into region j (or to the goal) until one
    passes the contact optimisation; append it to the trajectory."""
    regions = search.roadmap.regions
    overlap = regions[i].polygon.intersection(regions[j].polygon)
    current = tuple(float(v) for v in search.trajectory.poses[-1])
    length = len(search.trajectory)
    for attempt in range(search.options.max_samples):
        search.remaining()
        search.samples_tried += 1
        kind = _proposal(search, attempt, regions[j], current, goal)  # type: ignore[arg-type]
        if kind == "pivot":
            motion = _pivot(search, regions[j], current, goal)  # type: ignore[arg-type]
        elif kind.startswith("support"):
            motion = _support_pivot(search, regions[i], regions[j], current,  # type: ignore[arg-type]
                                    goal, rank=int(kind[-1]))
        else:
            motion = _sample(search, regions[i].polygon, overlap, current, regions[j].theta,
                             0 if kind == "straight" else attempt, goal)
        if motion is None:
            search.failures["collision"] += 1
            continue
        # Odd tries rest the object first, so fingers can regrasp before it moves.
        dwell = search.options.dwell_steps if attempt % 2 else 0
        search.trajectory.extend(np.array([current] * dwell + list(motion.poses)))
        if _check_contacts(search, length, goal):
            _report(search, i, j, attempt)
            return True
        search.trajectory.truncate(length)
    return False


# Tries in pairs (the odd one dwells first). An edge that turns an object touching nothing
# first sets it on a support and pivots there: turning it in the air needs a grasp that
# carries its whole weight by friction.
_TRIES = ("straight", "pivot")
_AIRBORNE_TRIES = ("support0", "support1", "straight", "pivot")


def _proposal(search: _Search, attempt: int, region: Region, current: Pose3,
              goal: bool) -> str:
    """The kind of motion of try ``attempt``: straight, pivot, support0/1 or random."""
    if not search.options.pivot_samples:
        return "straight" if attempt < 2 else "random"
    theta = search.scenario.goal.theta if goal else region.theta
    turning = abs(theta - current[2]) > 1e-9 and search.scenario.plane == "sagittal"
    airborne = turning and not contact_vertices(search.free, search.scenario.object, current,
                                                search.options.contact_tolerance)
    order = _AIRBORNE_TRIES if airborne else _TRIES
    return order[attempt // 2] if attempt // 2 < len(order) else "random"


def _pivot(search: _Search, region: Region, current: Pose3, goal: bool) -> Motion | None:
    """Turn about a corner that touches the environment into the next region's slice
    (or to the goal's orientation, then straight to the goal)."""
    scenario, o = search.scenario, search.options
    for vertex in contact_vertices(search.free, scenario.object, current, o.contact_tolerance):
        motion = _turn_about(search, region, current, vertex, goal)
        if motion is not None:
            return motion
    return None


def _support_pivot(search: _Search, here: Region, region: Region, current: Pose3,
                   goal: bool, rank: int) -> Motion | None:
    """Move (straight, within the current region) to the ``rank``-th nearest pose where an
    object vertex rests on an environment corner, then turn about that corner as
    ``_pivot`` does. Nearest first; None when there are fewer workable supports."""
    scenario, o = search.scenario, search.options
    found = 0
    within = here.polygon.buffer(1e-6)
    gravity = scenario.plane == "sagittal"
    for support, corner in vertex_supports(search.free, scenario.object, current, within,
                                           gravity):
        approach = build_motion(search.free, scenario.object, current, current, support,
                                "straight", o)
        if approach is None and max(abs(np.subtract(support, current))) > 1e-9:
            continue
        turn = _turn_about(search, region, support, corner, goal)
        if turn is None:
            continue
        if found == rank:
            poses = turn.poses if approach is None else np.vstack([approach.poses, turn.poses])
            return Motion(poses, support, turn.target, "pivot")
        found += 1
    return None


def _turn_about(search: _Search, region: Region, start: Pose3, pivot: np.ndarray,
                goal: bool) -> Motion | None:
    """The pivot from ``start`` about ``pivot`` into region (or on to the goal)."""
    scenario, o = search.scenario, search.options
    theta = scenario.goal.theta if goal else region.theta
    motion = pivot_motion(search.free, scenario.object, start, pivot, theta, o)
    if motion is None:
        return None
    end = motion.target
    if goal:
        rest = build_motion(search.free, scenario.object, end, end,
                            scenario.goal.as_tuple(), "straight", o)
        if rest is None:
            return None
        return Motion(np.vstack([motion.poses, rest.poses]), end, rest.target, "pivot")
    return motion if region.polygon.buffer(1e-6).covers(Point(end[0], end[1])) else None


def _sample(search: _Search, region, overlap, current, theta: float, attempt: int,
            goal: bool) -> Motion | None:
    t0 = time.perf_counter()
    scenario = search.scenario
    target = scenario.goal.as_tuple() if goal else \
        sample_target(overlap, current, theta, attempt, search.rng)
    via, kind = sample_via(region, current, target, attempt, search.rng, search.options)
    motion = build_motion(search.free, scenario.object, current, via, target, kind,
                          search.options)
    search.motion_time += time.perf_counter() - t0
    return motion


def _check_contacts(search: _Search, length: int, goal: bool) -> bool:
    """CTO over the new knots (and, incrementally, a window of recent steps), in chunks."""
    o = search.options
    total = len(search.trajectory)
    first = max(0, length - o.window)
    if not o.incremental:
        return _solve_range(search, 0, total, goal)
    chunk = max(o.chunk_steps, 1)
    stop = min(total, length + chunk)
    ok = _solve_chunk(search, first, length, stop, goal and stop == total)
    while ok and stop < total:
        first, stop = stop, min(total, stop + chunk)
        ok = _solve_chunk(search, first, first, stop, goal and stop == total)
    return ok


def _solve_chunk(search: _Search, first: int, fixed_end: int, stop: int, cost: bool) -> bool:
    """Solve steps first..stop-1; if that fails, retry once with ``wide_window`` steps
    before ``fixed_end`` freed: the steps already solved may have ended their contacts
    badly for what follows (a chunk does not see the next one)."""
    o = search.options
    if _solve_range(search, first, stop, cost):
        return True
    wide = max(0, fixed_end - o.wide_window)
    return wide < first and o.wide_window > o.window and \
        _solve_range(search, wide, stop, cost)


def _solve_range(search: _Search, first: int, stop: int, cost: bool) -> bool:
    """Solve steps first..stop-1 with the earlier steps fixed; store the solution."""
    o = search.options
    offset = max(0, first - 2)
    poses = search.trajectory.array()[offset:stop]
    boundary = search.trajectory.boundary(first)
    problem = build_problem(search.scenario, poses, o, first_step=first - offset,
                            boundary=boundary, with_cost=cost)
    result = solve_cto(problem, min(search.remaining(), o.cto_time_limit), o.solver)
    search.cto_calls += 1
    log.debug("contact optimisation of steps %d..%d: %s in %.2f s", first, stop - 1,
              result.status, result.build_time + result.solve_time)
    search.cto_build += result.build_time
    search.cto_solve += result.solve_time
    if result.status == "feasible" and not _exact_enough(search, result):
        if cost:  # the cost polish failed: settle for an exact feasible solution
            log.debug("final cost solve not exact; solving for feasibility instead")
            return _solve_range(search, first, stop, cost=False)
        search.failures["contact optimisation inexact"] += 1
        return False
    if result.status != "feasible" or result.solution is None:
        search.failures["contact optimisation " + result.status] += 1
        return False
    search.trajectory.store(problem, result.solution, offset)
    if cost:
        search.final = result
    return True


def _exact_enough(search: _Search, result: CtoResult) -> bool:
    """Polished solutions are exact; an envelope solution is kept only if its exact
    torque residual is well inside what `verify` accepts (plan-format rule 5)."""
    if result.polished:
        return True
    shape = search.scenario.object
    scale = shape.mass * 9.81 * shape.radius
    residual = result.torque_residual if result.torque_residual is not None else float("inf")
    return residual <= search.options.torque_tolerance * scale


def _report(search: _Search, i: int, j: int, attempt: int) -> None:
    log.debug("edge %d -> %d: motion %d accepted (%d steps)", i, j, attempt,
              len(search.trajectory))
    if search.progress is not None:
        search.progress({"region": j, "steps": len(search.trajectory),
                         "edges_tried": search.edges_tried, "cto_calls": search.cto_calls})


def _search_stats(search: _Search, elapsed: float) -> dict[str, Any]:
    final = search.final
    return {
        "planning_time_s": elapsed, "nodes_explored": search.nodes_explored,
        "cto_calls": search.cto_calls, "cto_time_s": search.cto_build + search.cto_solve,
        "cto_build_time_s": search.cto_build, "cto_solve_time_s": search.cto_solve,
        "motion_time_s": search.motion_time, "edges_tried": search.edges_tried,
        "samples_tried": search.samples_tried, "rejections": dict(search.failures),
        "incremental": search.options.incremental,
        "final_cto": None if final is None else {
            "objective": final.objective, "lower_bound": final.lower_bound, "gap": final.gap,
            "torque_residual": final.torque_residual, "polished": final.polished},
    }
