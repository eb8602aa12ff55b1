"""The contact level's calls for one sampled motion (paper Sec. IV-C), incremental by
default (docs/design.md, "Incremental contact optimisation"): the new knots in chunks of
``chunk_steps``, each with a window of the steps before it freed, a wider window on a
retry, and the whole motion once more when a later chunk fails. Every solution found is
stored in the search's trajectory; a rejection is counted by its reason."""

from __future__ import annotations

import logging
from dataclasses import replace

from vimiqp.contact import CtoResult, build_problem, solve_cto
from vimiqp.search.exactness import exact_enough, torque_scale
from vimiqp.search.state import OutOfTime, Search

log = logging.getLogger(__name__)


def check_contacts(search: Search, length: int, goal: bool) -> bool:
    """CTO over the new knots (and, incrementally, a window of recent steps), in chunks;
    with ``whole_motion_retry``, a motion whose later chunk fails is solved once more in
    one call, from ``wide_window`` steps before it to its end."""
    o = search.options
    goal = goal and not o.plan_cost  # else the whole plan's cost follows the search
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
        if ok and len(search.trajectory) > total:  # a rest was put in before the chunk
            stop, total = stop + len(search.trajectory) - total, len(search.trajectory)
    if not ok and stop > length + chunk and o.whole_motion_retry:
        # The earlier chunks, solved without seeing this one, may have chosen contacts it
        # cannot continue: a thin block laid down about its corner needs its squeeze from
        # the turn's start (docs/design.md). One call over the whole motion sees every knot.
        return _solve_range(search, max(0, length - o.wide_window), total, goal)
    return ok


def _solve_chunk(search: Search, first: int, fixed_end: int, stop: int, cost: bool) -> bool:
    """Solve steps first..stop-1; if that fails, retry once with ``wide_window`` steps
    before ``fixed_end`` freed: the steps already solved may have ended their contacts
    badly for what follows (a chunk does not see the next one)."""
    o = search.options
    if _solve_range(search, first, stop, cost):
        return True
    if first == fixed_end and _rest_before(search, first, stop, cost):
        return True  # a later chunk of the motion, after a rest on the table
    wide = max(0, fixed_end - o.wide_window)
    if wide >= first or o.wide_window <= o.window:
        return False  # the wider window would free no step that this one did not
    return _solve_range(search, wide, stop, cost)


def _rest_before(search: Search, first: int, stop: int, cost: bool) -> bool:
    """Traversal plane: put ``dwell_steps`` copies of the pose before step ``first`` in
    before it and solve the chunk again with them, after the narrow window failed and
    before the wide one (10-15 s a call on table-obstacles-02, docs/performance.md). The table
    holds a resting object, so during the rest the fingers can move to the contacts the
    chunk needs (paper Sec. V's alternating contacts); the wide window had to find them
    within the moving steps before. Whether it solved; if not, the rest is taken out."""
    o = search.options
    if not o.table_rests or search.scenario.plane != "traversal" or o.dwell_steps == 0:
        return False
    search.trajectory.insert_rest(first, o.dwell_steps)
    if _solve_range(search, first, stop + o.dwell_steps, cost):
        log.debug("a rest of %d steps before step %d", o.dwell_steps, first)
        return True
    search.trajectory.remove(first, o.dwell_steps)
    return False


def regrasp_arrival(search: Search, start: int, end: int,
                    forbidden: tuple[tuple[int | None, ...], ...]) -> bool:
    """Solve again the contacts of the accepted motion of steps start..end-1 (the
    trajectory's last steps), so that its last step holds none of the ``forbidden``
    grasps: its last chunk with ``wide_window`` steps before it freed, as a wide retry
    frees them. The new contacts are stored if there are some; else nothing changes."""
    o = search.options
    first = max(0, max(start, end - o.chunk_steps) - o.wide_window)
    return _solve_range(search, first, end, False, forbidden)


def _solve_range(search: Search, first: int, stop: int, cost: bool,
                 forbidden: tuple[tuple[int | None, ...], ...] = ()) -> bool:
    """Solve steps first..stop-1 with the earlier steps fixed; store the solution.
    ``forbidden``: grasps the last step may not hold (``CtoProblem.forbidden_grasps``).
    A failed call is counted by its reason; one with ``forbidden`` (an arrival regrasp,
    ``regrasp_arrival``) under its own name, since it rejects no sampled motion: the
    motion is kept with the grasp it had."""
    o = search.options
    reason = "arrival regrasp " if forbidden else "contact optimisation "
    offset = max(0, first - 2)
    poses = search.trajectory.array()[offset:stop]
    boundary = search.trajectory.boundary(first)
    problem = build_problem(search.scenario, poses, o, first_step=first - offset,
                            boundary=boundary, with_cost=cost)
    if forbidden:
        problem = replace(problem, forbidden_grasps=forbidden)
    result = solve_cto(problem, search.remaining(), o.solver)
    search.cto_calls += 1
    log.debug("contact optimisation of steps %d..%d: %s in %.2f s", first, stop - 1,
              result.status, result.build_time + result.solve_time)
    search.cto_build += result.build_time
    search.cto_solve += result.solve_time
    if result.status == "time_limit":  # the clock ends the whole search, never one motion
        raise OutOfTime
    if result.status == "feasible" and not exact_enough(search.scenario, o, result):
        if cost:  # the cost polish failed: settle for an exact feasible solution
            log.debug("final cost solve not exact; solving for feasibility instead")
            return _solve_range(search, first, stop, False, forbidden)
        search.failures[reason + "inexact"] += 1
        search.last_status = "inexact"
        return False
    if result.status != "feasible" or result.solution is None:
        search.failures[reason + result.status] += 1
        search.last_status = result.status
        return False
    search.trajectory.store(problem, result.solution, offset)
    _count_window(search, result)
    if cost:
        search.final = result
    return True


def _count_window(search: Search, result: CtoResult) -> None:
    """The kept window's figures for the plan's stats."""
    search.windows_kept += 1
    search.windows_polished += int(result.polished)
    residual = (result.torque_residual or 0.0) / torque_scale(search.scenario)
    search.worst_torque = residual if search.worst_torque is None \
        else max(search.worst_torque, residual)
