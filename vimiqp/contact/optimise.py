"""Solve a CTO problem: build, solve (feasibility, or the cost J by outer approximation),
polish to exact torques (``vimiqp.contact.polish``), decode. The model is changed only
through ``vimiqp.contact.edits``, whose context managers restore it.

A long feasibility call first tries constant grasps (``vimiqp.contact.grasps``), then
the schedule MILP. A call with the cost J is solved by outer approximation
(``vimiqp.contact.outer``), from the problem's known contacts if it has some (the whole
plan's cost).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from pyomo.common.gc_manager import PauseGC

from vimiqp.contact.convex import cost_value, time_left
from vimiqp.contact.cost import relative_gap
from vimiqp.contact.decode import ContactSolution, decode, residuals, step_residuals
from vimiqp.contact.edits import restore_values
from vimiqp.contact.grasps import Grasp, grasp_schedules
from vimiqp.contact.handles import ModelHandles
from vimiqp.contact.model import build_model
from vimiqp.contact.model_free_space import cut_moves
from vimiqp.contact.outer import Pool, grasp_pinned, improve_known, outer_approximation
from vimiqp.contact.polish import polish
from vimiqp.contact.problem import CtoProblem
from vimiqp.solver import SolveOutcome, SolverSession, model_size

log = logging.getLogger(__name__)

REFINED_STEPS = 4  # steps whose contact points cut the envelope in one refinement round

CtoStatus = Literal["feasible", "infeasible", "work_limit", "time_limit", "error"]


@dataclass(frozen=True)
class CtoResult:
    """Outcome of one contact optimisation. Times in seconds, residuals in N and N m."""

    status: CtoStatus
    solution: ContactSolution | None
    objective: float | None = None
    lower_bound: float | None = None
    gap: float | None = None
    build_time: float = 0.0
    solve_time: float = 0.0
    size: dict[str, int] = field(default_factory=dict)
    envelope_torque_residual: float | None = None  # before the exact polish
    torque_residual: float | None = None
    force_residual: float | None = None
    polished: bool = False
    grasp: tuple[int | None, ...] | None = None  # the constant grasp that solved it, if one did


def solve_cto(problem: CtoProblem, time_limit: float, solver: str = "highs") -> CtoResult:
    """Solve ``problem``; ``time_limit`` is the seconds left to the whole command.

    Every choice inside the call is bounded by deterministic work (the options' node,
    round and candidate counts), never by the clock, so the answer does not depend on
    the machine's speed. The clock only ends the call: one that reaches ``time_limit``
    has status ``time_limit``, whatever it found, and the search then stops as a timeout.

    With ``exact_polish`` (the default) the model is first solved with a one-piece
    envelope: a relaxation of every finer envelope, so its infeasibility proves the
    paper's model infeasible too. Its contact schedule is then polished to exact
    torques; only if that fails is the ``mccormick_segments``-piece model solved.
    A feasibility call of at least ``grasp_min_steps`` steps first tries constant
    grasps (``vimiqp.contact.grasps``) on the one-piece model: the first that
    solves and polishes is the answer; if none does, the MILP decides as above.

    Idle fingers' moves between knots are checked on the answer (``cut_moves``); where
    one cuts through the turning object, the call is solved again with that move kept
    out at inner points, up to ``sweep_rounds`` times (then ``work_limit``). Most moves
    never come near the object, so only a few get those rows.
    """
    deadline = time.perf_counter() + time_limit
    # A call builds and drops models of some 10^5 Python objects. With the collector on,
    # its full collections sweep the whole heap: 18 of them, 2.1-2.6 s of the corridor's
    # plan (measured, docs/performance.md "Faster contact calls"). Paused, the call's
    # garbage goes in young-generation collections after it: 0.6-0.7 s in all.
    with PauseGC():
        return _solve_swept(problem, deadline, solver)


def _solve_swept(problem: CtoProblem, deadline: float, solver: str) -> CtoResult:
    """``solve_cto`` by ``deadline`` (perf_counter s), with its sweep rounds."""
    spent = (0.0, 0.0)  # build and solve seconds of earlier rounds
    for _ in range(problem.options.sweep_rounds + 1):
        result = _solve_schedules(problem, deadline, solver)
        result = replace(result, build_time=result.build_time + spent[0],
                         solve_time=result.solve_time + spent[1])
        if result.solution is None or not problem.options.finger_sweeps:
            return result
        cut = cut_moves(problem, result.solution.positions, result.solution.facets)
        if not cut:
            return result
        log.debug("idle fingers cut through the turning object at %s: solved again with "
                  "their moves swept", sorted(cut))
        problem = replace(problem, swept_moves=problem.swept_moves | cut)
        spent = (result.build_time, result.solve_time)
    # The work budget is spent with a move still cutting through: a deterministic rejection.
    return replace(result, status="work_limit", solution=None)


def _solve_schedules(problem: CtoProblem, deadline: float, solver: str) -> CtoResult:
    """One solve of ``problem`` as ``solve_cto`` describes, without the sweep rounds."""
    o = problem.options
    if problem.start is not None:  # known exact contacts: the finer envelope from the start
        return _clocked(_solve_once(problem, deadline, solver), deadline)
    grasps = grasp_schedules(problem, o.grasp_candidates) if o.exact_polish \
        and len(problem.steps) >= o.grasp_min_steps else ()
    if o.exact_polish and o.mccormick_segments > o.coarse_segments:
        coarse = replace(problem, options=o.with_overrides(mccormick_segments=o.coarse_segments))
        result = _solve_once(coarse, deadline, solver, grasps)
        if result.status in ("infeasible", "time_limit") or result.polished:
            return _clocked(result, deadline)
        grasps = ()  # every one was tried on the relaxation
        fine = _solve_once(problem, deadline, solver, grasps)
        if problem.with_cost:
            return _clocked(min((result, fine), key=_rank), deadline)
        return _clocked(_refined(problem, fine, deadline, solver), deadline)
    return _clocked(_solve_once(problem, deadline, solver, grasps), deadline)


def _refined(problem: CtoProblem, result: CtoResult, deadline: float, solver: str
             ) -> CtoResult:
    """Where a feasibility call's envelope torques are not exact and the polish found no
    exact ones, cut the envelope's pieces at the contact points of the worst steps and
    solve again, up to ``envelope_refinements`` times.

    At a piece's edge the envelope is exact (w = s g), so the MILP can no longer buy a
    torque there that the contact point cannot give: seen where a wall or a workspace
    stops the point mid-piece (s = 0.483 of the peg's facet, inside the piece
    0.425-0.5). Each cut only splits a piece, so the model stays a relaxation of the
    paper's and an infeasible answer is still a proof."""
    spent = (0.0, 0.0)  # build and solve seconds of the earlier rounds
    for _ in range(problem.options.envelope_refinements):
        if result.status != "feasible" or result.polished or result.solution is None \
                or time.perf_counter() >= deadline:
            break
        cuts = refinement_breaks(problem, result.solution)
        if not cuts:
            break
        log.debug("envelope not exact at s = %s: solved again with the pieces cut there",
                  ", ".join(f"{c:.4f}" for c in cuts))
        spent = (spent[0] + result.build_time, spent[1] + result.solve_time)
        problem = replace(problem, envelope_breaks=problem.envelope_breaks + cuts)
        result = _solve_once(problem, deadline, solver)
    return replace(result, build_time=result.build_time + spent[0],
                   solve_time=result.solve_time + spent[1])


def refinement_breaks(problem: CtoProblem, solution: ContactSolution) -> tuple[float, ...]:
    """The contact points s (ascending) of the fingers touching at the ``REFINED_STEPS``
    steps whose exact torque residual is worst and above ``torque_tolerance`` of m g R."""
    torques = step_residuals(problem, solution)[1]
    worst = [i for i in np.argsort(-torques, kind="stable")[:REFINED_STEPS]
             if torques[i] > problem.options.torque_tolerance * problem.torque_scale]
    return tuple(sorted({float(solution.s[c, i]) for i in worst
                         for c in range(problem.fingers) if solution.facets[c, i] >= 0}))


def _clocked(result: CtoResult, deadline: float) -> CtoResult:
    """A call that ended past the command's deadline may have had a solve cut short by
    the clock, so nothing it found counts: its status is ``time_limit``."""
    if time.perf_counter() >= deadline and result.status != "time_limit":
        return replace(result, status="time_limit")
    return result


def _rank(result: CtoResult) -> tuple[bool, bool, float]:
    """Order two answers to one cost call: a solution, exact torques, then the lower J
    (a finer model that ran out of time can be worse than the relaxation's answer; seen:
    J 1104 against 27 on the 20-step carry). A feasibility call keeps the finer answer,
    whose envelope torques are the closer."""
    objective = result.objective if result.objective is not None else 0.0
    return result.status != "feasible", not result.polished, objective


@dataclass(frozen=True)
class _Built:
    """When a call's model was built (perf_counter s), how long that took, its size."""

    start: float
    build_time: float
    size: dict[str, int]

    def solve_time(self) -> float:
        return time.perf_counter() - self.start - self.build_time


def _solve_once(problem: CtoProblem, deadline: float, solver: str,
                grasps: tuple[Grasp, ...] = ()) -> CtoResult:
    start = time.perf_counter()
    h = build_model(problem)
    built = _Built(start, time.perf_counter() - start, model_size(h.model))
    session = SolverSession(h.model, solver, problem.options.mip_node_limit)
    if problem.with_cost and problem.start is not None:
        outcome, bound, pool = improve_known(h, problem, session, deadline, problem.start)
    elif problem.with_cost:
        outcome, bound, pool = outer_approximation(h, problem, session, deadline, grasps)
    else:
        held = _solve_by_grasp(h, problem, session, deadline, grasps, built)
        if held is not None:
            return held
        outcome = session.solve(time_left(deadline), rel_gap=1.0)
        bound, pool = (0.0 if outcome.has_solution else None), []
    if not outcome.has_solution:
        return CtoResult(_failed_status(outcome), None, solve_time=built.solve_time(),
                         build_time=built.build_time, size=built.size)
    envelope = residuals(problem, decode(h.model, problem))[1]
    # contacts improved from known exact ones are polished already (outer.improve_known)
    polished = problem.start is not None or (
        problem.options.exact_polish and _polish_pool(h, problem, session, deadline, pool))
    objective_value = cost_value(h) if problem.with_cost else 0.0
    return _result(h, problem, built, envelope, polished, objective_value, bound)


def _failed_status(outcome: SolveOutcome) -> CtoStatus:
    """A call without a solution: proved infeasible, a solver error, its work budget spent
    (``mip_node_limit``, HiGHS's QP iteration limit), or out of time."""
    if outcome.status == "error":
        log.warning("contact optimisation: %s", outcome.reason)
    return outcome.status if outcome.status in ("infeasible", "error", "work_limit") \
        else "time_limit"


def _polish_pool(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                 deadline: float, pool: Pool) -> bool:
    """Polish the loaded solution, then each next cheapest of ``pool`` until one polishes
    (it is then loaded) or the pool is spent: the cheapest schedule may admit no exact
    torques (one finger handing the weight to the other, which only the envelope
    allows); the next cheapest may."""
    if polish(h, P, session, deadline):
        return True
    for _, values in pool[1:]:
        restore_values(h, values)
        if polish(h, P, session, deadline):
            return True
    return False


def _solve_by_grasp(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                    deadline: float, grasps: tuple[Grasp, ...], built: _Built
                    ) -> CtoResult | None:
    """The first of ``grasps`` that solves and polishes, as the call's result."""
    for grasp in grasps:
        envelope = _try_grasp(h, P, session, deadline, grasp)
        if envelope is not None:
            log.debug("constant grasp %s solved and polished", grasp.facets)
            return replace(_result(h, P, built, envelope, True, 0.0, 0.0), grasp=grasp.facets)
    return None


def _result(h: ModelHandles, P: CtoProblem, built: _Built, envelope: float,  # noqa: N803
            polished: bool, objective_value: float, bound: float | None) -> CtoResult:
    """A feasible result from the solution loaded in the model, with its exact residuals."""
    sol = decode(h.model, P)
    force_res, torque_res = residuals(P, sol)
    return CtoResult("feasible", sol, objective_value, bound,
                     relative_gap(objective_value, bound),
                     build_time=built.build_time, solve_time=built.solve_time(),
                     size=built.size, envelope_torque_residual=envelope,
                     torque_residual=torque_res, force_residual=force_res, polished=polished)


def _try_grasp(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
               deadline: float, grasp: Grasp) -> float | None:
    """Solve with ``grasp`` pinned and polish; the envelope's torque residual if both
    succeed (the exact solution is then loaded), else None."""
    with grasp_pinned(h, grasp):
        outcome = session.solve(time_left(deadline), rel_gap=1.0)
        if not outcome.has_solution:
            return None
        envelope = residuals(P, decode(h.model, P))[1]
        return envelope if polish(h, P, session, deadline) else None
