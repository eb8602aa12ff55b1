"""Solve a CTO problem: build, solve (feasibility, or the cost J by outer approximation),
polish to exact torques (``vimiqp.contact.polish``), decode. The model is changed only
through ``vimiqp.contact.edits``, whose context managers restore it.

A long feasibility call first tries constant grasps (``vimiqp.contact.grasps``), then
the schedule MILP. HiGHS solves MILPs and convex QPs but not MIQPs, so the final call's
convex MIQP is solved by outer approximation: a MILP master whose squares are epigraph
variables bounded below by tangent (perspective) cuts gives a lower bound; with its
binaries fixed, a convex QP gives an upper bound; cuts at both points are added and the
loop repeats until the relative gap is at most ``options.mip_gap``. Every upper-bound
solution is kept, so that a cheapest schedule without exact torques can give way to the
next one.
"""

from __future__ import annotations

import logging
import time
from contextlib import AbstractContextManager
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
import pyomo.environ as pyo

from vimiqp.contact.convex import cost_value, solve_qp, time_left
from vimiqp.contact.decode import ContactSolution, decode, residuals
from vimiqp.contact.edits import (
    Snapshot,
    keep_tangent_cuts,
    keep_tangent_cuts_here,
    objective,
    pinned,
    pinned_here,
    restore_values,
    snapshot,
)
from vimiqp.contact.grasps import Grasp, grasp_schedules
from vimiqp.contact.handles import ModelHandles
from vimiqp.contact.model import build_model
from vimiqp.contact.model_free_space import cut_moves
from vimiqp.contact.polish import polish
from vimiqp.contact.problem import CtoProblem
from vimiqp.solver import SolveOutcome, SolverSession, model_size

log = logging.getLogger(__name__)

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
    grasps = grasp_schedules(problem, o.grasp_candidates) if o.exact_polish \
        and len(problem.steps) >= o.grasp_min_steps else ()
    if o.exact_polish and o.mccormick_segments > o.coarse_segments:
        coarse = replace(problem, options=o.with_overrides(mccormick_segments=o.coarse_segments))
        result = _solve_once(coarse, deadline, solver, grasps)
        if result.status in ("infeasible", "time_limit") or result.polished:
            return _clocked(result, deadline)
        grasps = ()  # every one was tried on the relaxation
        fine = _solve_once(problem, deadline, solver, grasps)
        return _clocked(min((result, fine), key=_rank) if problem.with_cost else fine, deadline)
    return _clocked(_solve_once(problem, deadline, solver, grasps), deadline)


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
    if problem.with_cost:
        outcome, bound, pool = _outer_approximation(h, problem, session, deadline, grasps)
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
    polished = problem.options.exact_polish and _polish_pool(h, problem, session, deadline,
                                                            pool)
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
                     _relative_gap(objective_value, bound),
                     build_time=built.build_time, solve_time=built.solve_time(),
                     size=built.size, envelope_torque_residual=envelope,
                     torque_residual=torque_res, force_residual=force_res, polished=polished)


def _try_grasp(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
               deadline: float, grasp: Grasp) -> float | None:
    """Solve with ``grasp`` pinned and polish; the envelope's torque residual if both
    succeed (the exact solution is then loaded), else None."""
    with _grasp_pinned(h, grasp):
        outcome = session.solve(time_left(deadline), rel_gap=1.0)
        if not outcome.has_solution:
            return None
        envelope = residuals(P, decode(h.model, P))[1]
        return envelope if polish(h, P, session, deadline) else None


def _grasp_pinned(h: ModelHandles, grasp: Grasp) -> AbstractContextManager[None]:
    """The facet binaries T pinned to ``grasp`` at every step (restored on exit)."""
    held = dict(zip(h.model.C, grasp.facets, strict=True))
    keys = list(h.facet_binary.keys())
    return pinned([h.facet_binary[key] for key in keys],
                  [1.0 if key[1] == held[key[0]] else 0.0 for key in keys])


def _relative_gap(objective_value: float | None, bound: float | None) -> float | None:
    if objective_value is None or bound is None:
        return None
    return max(objective_value - bound, 0.0) / max(abs(objective_value), 1e-6)


Pool = list[tuple[float, Snapshot]]  # (true J, solution) of schedules with a QP solution


def _outer_approximation(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                         deadline: float, grasps: tuple[Grasp, ...] = ()
                         ) -> tuple[SolveOutcome, float | None, Pool]:
    """Convex MIQP by outer approximation: the best outcome, the lower bound, and every
    upper-bound solution found, cheapest first (the best is left loaded in the model).

    The constant grasps' QPs, or a feasibility MILP's, give the first upper bounds and
    cut points, so the first master is already tight (and an infeasible call is proved
    at the price of a feasibility solve); each master starts from the best so far."""
    cost = h.the_cost()
    scale = np.array([1.0 if cost.weight[i] == P.options.weight_force else 10.0
                      for i in h.model.Q])
    for sign in (-1.0, 1.0):
        keep_tangent_cuts(h, sign * scale)
    binaries = h.free_binaries()
    pool = _grasp_pool(h, session, deadline, grasps, binaries)
    if not pool:
        first = _feasible_schedule(h, session, deadline)
        if not first.has_solution:
            return first, None, []
        _add_to_pool(pool, *_upper_bound(h, session, deadline, binaries))
    bound = _master_loop(h, P, session, deadline, binaries, pool)
    if not pool:  # schedules, but no QP solved within its budgets: no upper bound
        return SolveOutcome("work_limit", None, None, 0.0), None, []
    restore_values(h, pool[0][1])
    return SolveOutcome("feasible", pool[0][0], bound, 0.0), bound, pool


def _master_loop(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                 deadline: float, binaries: list[pyo.Var], pool: Pool) -> float | None:
    """Masters and upper bounds until the gap is at most ``mip_gap``, ``oa_iterations``
    rounds; the best lower bound (``pool`` grows in place)."""
    bound = None
    for _ in range(P.options.oa_iterations):
        if pool:
            restore_values(h, pool[0][1])
        master = session.solve(time_left(deadline), rel_gap=1e-5, warm_start=bool(pool))
        if not master.has_solution:
            break
        if master.bound is not None:  # a master stopped by its node limit still has a dual bound
            bound = master.bound if bound is None else max(bound, master.bound)
        keep_tangent_cuts_here(h)
        _add_to_pool(pool, *_upper_bound(h, session, deadline, binaries))
        gap = _relative_gap(pool[0][0], bound) if pool else None
        log.debug("outer approximation: master %s in %.2f s, bound %s, best %s, gap %s",
                  master.status, master.seconds, bound, pool[0][0] if pool else None, gap)
        if gap is not None and gap <= P.options.mip_gap:
            break
    return bound


def _add_to_pool(pool: Pool, value: float, values: Snapshot | None) -> None:
    if values is not None:
        pool.append((value, values))
        pool.sort(key=lambda entry: entry[0])


def _grasp_pool(h: ModelHandles, session: SolverSession, deadline: float,
                grasps: tuple[Grasp, ...], binaries: list[pyo.Var]) -> Pool:
    """The QP solutions of the constant grasps that have a schedule, cheapest first:
    upper bounds, and cuts, before the first master."""
    pool: Pool = []
    for grasp in grasps:
        # HiGHS's QP solver can stall on one grasp (seen: 20 s without progress on a
        # squeeze); its iteration limit (solver.HIGHS_OPTIONS) stops it, not the clock.
        with _grasp_pinned(h, grasp):
            if not _feasible_schedule(h, session, deadline).has_solution:
                continue
            value, values = _upper_bound(h, session, deadline, binaries)
        log.debug("grasp %s: J %.6g", grasp.facets, value)
        _add_to_pool(pool, value, values)
    return pool


def _feasible_schedule(h: ModelHandles, session: SolverSession, deadline: float
                       ) -> SolveOutcome:
    """Solve the model for feasibility only (the cost switched off)."""
    with objective(h, 0.0):
        return session.solve(time_left(deadline), rel_gap=1.0)


def _upper_bound(h: ModelHandles, session: SolverSession, deadline: float,
                 binaries: list[pyo.Var]) -> tuple[float, Snapshot | None]:
    """With the loaded schedule fixed, the convex QP: its true J and a snapshot of its
    solution (inf, None without one); tangent cuts are added at its point."""
    with pinned_here(binaries, integral=True):
        if not solve_qp(h, session, deadline).has_solution:
            return np.inf, None
        keep_tangent_cuts_here(h)
        return cost_value(h), snapshot(h)
