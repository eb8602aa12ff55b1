"""VI-MIQP (paper Algorithm 2): the forward pass over the valued roadmap with
backtracking, sampling object motions (Sec. IV-B) and checking each with the contact
optimisation (Sec. IV-C).

The search is a pure function with local state: nothing is written onto the roadmap.
No path, infeasible (proven by ``vimiqp.search.proofs`` before the search), exhausted
(the sampling budget ran out: no proof) and time-limit are results (the plan's status),
never exceptions.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from vimiqp.contact import CtoResult
from vimiqp.geometry.collision import free_space
from vimiqp.geometry.surfaces import settle_poses, world_surfaces
from vimiqp.motion.proposals import (
    Edge,
    EdgeTries,
    paced_for_fingers,
    regrasp_steps,
    with_rest,
)
from vimiqp.options import PlannerOptions
from vimiqp.planfile import FinalCto, Plan, PlanStats, RoadmapStats, SearchStats
from vimiqp.roadmap import (
    Region,
    build_roadmap,
    slice_neighbours,
    successors_by_value,
    value_iteration,
)
from vimiqp.scenario import Scenario
from vimiqp.search.plan_cost import optimise_plan_cost
from vimiqp.search.proofs import disprove
from vimiqp.search.reentry import EdgeRun, Frame, regrasp, resample
from vimiqp.search.screening import SCREENED_OUT, screened
from vimiqp.search.state import OutOfTime, Progress, Search
from vimiqp.search.trajectory import plan_from_trajectory
from vimiqp.search.verdicts import exhausted_message, leg_verdict, rejections
from vimiqp.search.windows import check_contacts

log = logging.getLogger(__name__)

def plan(scenario: Scenario, options: PlannerOptions | None = None,
         rng: np.random.Generator | None = None, progress: Progress | None = None,
         started_at: float | None = None) -> Plan:
    """Plan ``scenario``; the plan's status says solved, no_path, infeasible (proven),
    exhausted (no proof) or timeout.

    ``options.time_limit`` counts from ``started_at`` (a ``time.perf_counter()`` reading,
    e.g. when the command began, so that its start-up counts too), else from now. The
    clock only ends the search; it never chooses between motions."""
    options = options or scenario.planner
    rng = rng if rng is not None else np.random.default_rng(options.seed)
    start = time.perf_counter()
    deadline = (start if started_at is None else started_at) + options.time_limit
    disproof = disprove(scenario, options, max(deadline - start, 0.01))
    if disproof is not None:
        stats = PlanStats(planning_time_s=time.perf_counter() - start)
        return plan_from_trajectory(scenario, None, "infeasible", disproof.message, stats, ())
    roadmap = build_roadmap(scenario, options)
    values = value_iteration(roadmap)
    roadmap_stats = RoadmapStats(nodes=len(roadmap.regions), edges=len(roadmap.edges),
                                 value_iterations=values.iterations, seed=options.seed,
                                 time_s=time.perf_counter() - start)
    if not values.reachable:
        stats = PlanStats(planning_time_s=time.perf_counter() - start, roadmap=roadmap_stats)
        return plan_from_trajectory(scenario, None, "no_path", "roadmap: " + values.message,
                                    stats, ())
    search = Search(scenario, options, roadmap, values, rng,
                     deadline, progress, free=free_space(scenario.environment))
    search.trajectory.extend(np.array([scenario.start.as_tuple()]))
    status, message, path = _run(search)
    if status == "solved":
        status, message = _whole_plan_cost(search)
    stats = _search_stats(search, time.perf_counter() - start, roadmap_stats)
    return plan_from_trajectory(scenario, search.trajectory, status, message, stats, path)


def plan_contacts(scenario: Scenario, legs: list[np.ndarray],
                  options: PlannerOptions | None = None, final_cost: bool = True) -> Plan:
    """Contacts for a given object motion: the contact level alone, for a user who knows
    how the object should move. ``legs`` are consecutive pieces of the trajectory (K x 3
    poses each, world frame, metres and radians, the start pose excluded), each checked
    as the search checks one sampled motion (incremental windows and chunks); the last
    one gets the final cost unless ``final_cost`` is False. Knots within ``contact_snap``
    of a surface are settled onto it, as the search settles a sampled motion
    (``vimiqp.geometry.surfaces``); the last pose is kept. The plan is solved, or at the
    first leg that fails infeasible (its last contact call was proven infeasible, given the
    contacts already fixed before it) or exhausted (a work limit or an inexact solution:
    no proof), or timeout."""
    options = options or scenario.planner
    start = time.perf_counter()
    search = Search(scenario, options, None, None,
                     np.random.default_rng(options.seed), start + options.time_limit, None,
                     free=free_space(scenario.environment))
    search.trajectory.extend(np.array([scenario.start.as_tuple()]))
    status, message = "solved", ""
    try:
        surfaces = world_surfaces(scenario.environment)
        for k, leg in enumerate(legs):
            length = len(search.trajectory)
            # settled like a sampled motion (a force only where bodies touch); the goal kept
            poses = settle_poses(scenario.object, np.asarray(leg, dtype=float).reshape(-1, 3),
                                 surfaces, options.contact_snap, keep_last=k == len(legs) - 1)
            search.trajectory.extend(poses)
            if not check_contacts(search, length, goal=final_cost and k == len(legs) - 1):
                status, message = leg_verdict(search.last_status, k, length)
                break
        if status == "solved" and final_cost:
            status, message = _whole_plan_cost(search)
    except OutOfTime:
        status, message = "timeout", f"time limit of {options.time_limit:g} s reached"
    stats = _search_stats(search, time.perf_counter() - start)
    return plan_from_trajectory(scenario, search.trajectory, status, message, stats, ())


def _whole_plan_cost(search: Search) -> tuple[str, str]:
    """The final cost over every step of the solved plan (``plan_cost``): solved, or
    timeout if the clock ends it (it never decides what is kept)."""
    if not search.options.plan_cost:
        return "solved", ""
    whole = optimise_plan_cost(search.scenario, search.trajectory, search.options,
                               search.deadline)
    search.cto_calls += 1
    search.cto_build += whole.result.build_time
    search.cto_solve += whole.result.solve_time
    if whole.status == "time_limit":
        return "timeout", (f"time limit of {search.options.time_limit:g} s reached in the "
                           "final cost over the whole plan")
    search.whole = whole
    return "solved", ""


def _run(search: Search) -> tuple[str, str, tuple[int, ...]]:
    """The forward pass; returns (status, message, region path)."""
    roadmap, _ = search.graph()
    stack = [Frame(roadmap.start_region, 1)]
    try:
        while stack:
            frame = stack[-1]
            search.nodes_explored += 1
            if frame.region == roadmap.goal_region and _reach_goal(search, frame):
                return "solved", "", tuple(f.region for f in stack)
            nxt = _expand(search, stack)
            if nxt is None:
                _backtrack(search, stack)
            else:
                stack.append(nxt)
    except OutOfTime:
        return "timeout", f"time limit of {search.options.time_limit:g} s reached; " + \
            _explored(search), tuple(f.region for f in stack)
    return "exhausted", exhausted_message(search.edges_tried, search.samples_tried,
                                          search.cto_calls, search.failures,
                                          search.options.max_samples), ()


def _explored(search: Search) -> str:
    return (f"tried {search.edges_tried} edges and {search.samples_tried} sampled motions "
            f"(rejected by {rejections(search.failures)})")


def _expand(search: Search, stack: list[Frame]) -> Frame | None:
    """Try the successors of the top region by increasing value; the first that gets a
    feasible motion becomes the next frame."""
    frame = stack[-1]
    on_path = frozenset(f.region for f in stack)
    path = tuple(f.region for f in stack)
    roadmap, values = search.graph()
    successors = list(successors_by_value(roadmap, values, frame.region,
                                          on_path | frame.tried))
    if search.options.successor_order == "random":  # ablation: no value-iteration guidance
        search.rng.shuffle(successors)
    for j in successors:
        frame.tried.add(j)
        if (path, j) in search.dead:
            continue
        run = frame.resume.pop(j, None)  # an edge reopened by reentry.resample goes on
        if run is None:  # a new edge; a reopened one keeps its edge's siblings
            search.edges_tried += 1
            # where a pivot may end instead (Edge.siblings): j's slice, not dead on this path
            siblings = tuple(roadmap.regions[k] for k in
                             slice_neighbours(roadmap, frame.region, j, on_path | frame.tried)
                             if (path, k) not in search.dead)
            run = _edge_run(search, frame.region, j, False, siblings)
        arrived = _try_edge(search, frame.region, j, goal=False, run=run)
        if arrived is not None:
            frame.tried.add(arrived)
            return Frame(arrived, len(search.trajectory), via=(j, run))
        search.dead.add((path, j))  # V(E_ij) = inf (Sec. IV-A.3), for this path
        log.debug("edge %d -> %d failed", frame.region, j)
    return None


def _backtrack(search: Search, stack: list[Frame]) -> None:
    """Pop the region and its motion; the parent goes on with the edge that reached it
    (its next motions: ``reentry.resample``), or else with its other successors. First, the
    same motion may arrive again with another grasp (``reentry.regrasp``)."""
    frame = stack.pop()
    if stack:
        stack[-1].height = max(stack[-1].height, frame.height + 1)
        if regrasp(search, stack, frame):
            return
        if not resample(search, stack, frame):
            search.dead.add((tuple(f.region for f in stack), frame.region))
        search.trajectory.truncate(stack[-1].length)
    log.debug("backtrack from region %d", frame.region)


def _reach_goal(search: Search, frame: Frame) -> bool:
    """The final motion to the exact goal pose, with the quadratic cost."""
    return _try_edge(search, frame.region, frame.region, goal=True) is not None


def _edge_run(search: Search, i: int, j: int, goal: bool,
              siblings: tuple[Region, ...] = ()) -> EdgeRun:
    """The tries of the edge i -> j (or to the goal) from the current pose."""
    roadmap = search.graph()[0]
    edge = Edge(search.scenario, paced_for_fingers(search.scenario, search.options), search.free,
                roadmap.regions[i], roadmap.regions[j], goal, siblings,
                enters_goal_region=j == roadmap.goal_region)
    x, y, theta = (float(v) for v in search.trajectory.poses[-1])
    t0 = time.perf_counter()
    tries = EdgeTries(edge, (x, y, theta), search.rng)  # makes the deterministic motions
    search.motion_time += time.perf_counter() - t0
    return EdgeRun(tries)


def _try_edge(search: Search, i: int, j: int, goal: bool,
              run: EdgeRun | None = None) -> int | None:
    """Sample motions from the current pose into region j (or to the goal) until one
    passes the contact optimisation; append it to the trajectory and return the region
    it ends in (j, or one of its edge's siblings where a pivot ends); None if none
    passes. ``run`` (updated) holds the edge's tries, new or going on from earlier ones
    from the same pose; without it the edge is new and has no siblings."""
    run = run or _edge_run(search, i, j, goal)
    tries, current = run.tries, run.tries.current
    length = len(search.trajectory)
    for attempt in range(run.next_attempt, search.options.max_samples):
        if tries.kind(attempt) == "random" and not tries.targets_left():
            log.debug("edge %d -> %d: no target left away from the ends given up", i, j)
            break
        run.next_attempt = attempt + 1
        search.remaining()
        search.samples_tried += 1
        t0 = time.perf_counter()
        motion = tries.motion(attempt)
        search.motion_time += time.perf_counter() - t0
        if motion is None:
            search.failures["collision"] += 1
            continue
        # Odd tries rest the object first (or where it first touches down, from the air),
        # so fingers can regrasp before it moves on.
        dwell = regrasp_steps(search.scenario, search.options) if attempt % 2 else 0
        # A motion no forces can balance at some knot never goes to the contact level.
        motion = screened(search.scenario, search.options, tries, attempt, motion,
                          search.trajectory.array()[max(0, length - 2):], dwell, search.screen)
        if motion is None:
            search.failures[SCREENED_OUT] += 1
            continue
        search.trajectory.extend(with_rest(current, motion, dwell))
        if check_contacts(search, length, goal):
            arrived = j if goal else tries.edge.arrival_index(motion.target)
            _report(search, i, arrived, attempt)
            return arrived
        search.trajectory.truncate(length)
        run.rejected += 1
        if run.rejected == search.options.edge_rejections:
            # The contacts the accepted prefix ends with, fixed, may be what no motion of
            # this edge can start from: the search backtracks and may come back to it with
            # others (docs/design.md, "Edges given up")
            log.debug("edge %d -> %d given up after %d rejected motions", i, j, run.rejected)
            search.edges_given_up += 1
            break
    return None


def _report(search: Search, i: int, j: int, attempt: int) -> None:
    log.debug("edge %d -> %d: motion %d accepted (%d steps)", i, j, attempt,
              len(search.trajectory))
    if search.progress is not None:
        search.progress({"region": j, "steps": len(search.trajectory),
                         "edges_tried": search.edges_tried, "cto_calls": search.cto_calls})


def _search_stats(search: Search, elapsed: float,
                  roadmap: RoadmapStats | None = None) -> PlanStats:
    """The plan's stats after a search that took ``elapsed`` seconds in all."""
    counts = SearchStats(
        nodes_explored=search.nodes_explored, cto_calls=search.cto_calls,
        cto_time_s=search.cto_build + search.cto_solve, cto_build_time_s=search.cto_build,
        cto_solve_time_s=search.cto_solve, motion_time_s=search.motion_time,
        edges_tried=search.edges_tried, samples_tried=search.samples_tried,
        edges_given_up=search.edges_given_up, edges_resampled=search.edges_resampled,
        arrivals_regrasped=search.arrivals_regrasped,
        rejections=dict(search.failures), incremental=search.options.incremental,
        final_cto=search.whole.final_cto() if search.whole is not None
        else None if search.final is None else _final_cto(search.final),
        windows_kept=search.windows_kept, windows_polished=search.windows_polished,
        worst_torque_residual=search.worst_torque)
    screen = search.screen.stats() if search.roadmap is not None else None  # no sampling
    return PlanStats(planning_time_s=elapsed, roadmap=roadmap, search=counts, screen=screen)


def _final_cto(final: CtoResult) -> FinalCto:
    return FinalCto(objective=final.objective, lower_bound=final.lower_bound, gap=final.gap,
                    torque_residual=final.torque_residual, polished=final.polished)
