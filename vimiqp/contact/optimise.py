"""Solve a CTO problem: build, solve (feasibility, or the cost J by outer approximation),
polish to exact torques, decode.

HiGHS solves MILPs and convex QPs but not MIQPs, so the final call's convex MIQP is
solved by outer approximation: a MILP master whose squares are epigraph variables
bounded below by tangent cuts gives a lower bound; with its binaries fixed, a convex
QP gives an upper bound; cuts at both points are added and the loop repeats until the
relative gap is at most ``options.mip_gap``.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np
import pyomo.environ as pyo

from vimiqp.contact.decode import ContactSolution, decode, residuals
from vimiqp.contact.model import build_model
from vimiqp.contact.problem import CtoProblem
from vimiqp.errors import SolverError
from vimiqp.solver import SolveOutcome, SolverSession, model_size

log = logging.getLogger(__name__)

CtoStatus = Literal["feasible", "infeasible", "time_limit"]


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


def solve_cto(problem: CtoProblem, time_limit: float, solver: str = "highs") -> CtoResult:
    """Solve ``problem`` within ``time_limit`` seconds.

    With ``exact_polish`` (the default) the model is first solved with a one-piece
    envelope: a relaxation of every finer envelope, so its infeasibility proves the
    paper's model infeasible too. Its contact schedule is then polished to exact
    torques; only if that fails is the ``mccormick_segments``-piece model solved.
    """
    deadline = time.perf_counter() + time_limit
    if problem.options.exact_polish and \
            problem.options.mccormick_segments > problem.options.coarse_segments:
        coarse = replace(problem, options=problem.options.with_overrides(
            mccormick_segments=problem.options.coarse_segments))
        # A cost solve must not settle for a linearised (far from optimal) polish here.
        result = _solve_once(coarse, deadline, solver, linearise=not problem.with_cost)
        if result.status == "infeasible" or result.polished:
            return result
        if time.perf_counter() >= deadline:
            return result if result.status == "feasible" else replace(result, status="time_limit")
    return _solve_once(problem, deadline, solver, linearise=True)


def _solve_once(problem: CtoProblem, deadline: float, solver: str,
                linearise: bool) -> CtoResult:
    start = time.perf_counter()
    m = build_model(problem)
    build_time = time.perf_counter() - start
    size = model_size(m)
    session = SolverSession(m, solver)
    if problem.with_cost:
        outcome, bound = _outer_approximation(m, problem, session, deadline)
    else:
        outcome = session.solve(deadline - time.perf_counter(), rel_gap=1.0)
        bound = 0.0 if outcome.has_solution else None
    solve_time = time.perf_counter() - start - build_time
    base = dict(build_time=build_time, size=size)
    if not outcome.has_solution:
        status: CtoStatus = "infeasible" if outcome.status == "infeasible" else "time_limit"
        return CtoResult(status, None, solve_time=solve_time, **base)  # type: ignore[arg-type]
    envelope = residuals(problem, decode(m, problem))[1]
    polished = problem.options.exact_polish and _polish(m, problem, session, deadline,
                                                       linearise)
    sol = decode(m, problem)
    force_res, torque_res = residuals(problem, sol)
    objective = _cost_value(m, problem) if problem.with_cost else 0.0
    gap = _relative_gap(objective, bound)
    return CtoResult("feasible", sol, objective, bound, gap,
                     solve_time=time.perf_counter() - start - build_time,
                     envelope_torque_residual=envelope, torque_residual=torque_res,
                     force_residual=force_res, polished=polished, **base)  # type: ignore[arg-type]


def _relative_gap(objective: float | None, bound: float | None) -> float | None:
    if objective is None or bound is None:
        return None
    return max(objective - bound, 0.0) / max(abs(objective), 1e-6)


def _binaries(m: pyo.ConcreteModel) -> list[pyo.Var]:
    return [v for v in m.component_data_objects(pyo.Var) if v.is_binary() and not v.fixed]


Pinned = list[tuple[pyo.Var, float | None, float | None]]


def _fix(variables: list[pyo.Var], integral: bool) -> Pinned:
    """Pin variables at their values through their bounds, not ``Var.fix()``: the
    persistent solver then only changes column bounds, where fixing would make it
    rebuild every constraint that mentions them (measured: 2/3 of planning time)."""
    saved: Pinned = []
    for v in variables:
        value = pyo.value(v)
        saved.append((v, v.lb, v.ub))
        if integral:
            value = round(value)
            v.domain = pyo.Reals  # a QP with integer columns is refused, even pinned ones
        v.setlb(value)
        v.setub(value)
    return saved


def _unfix(saved: Pinned, integral: bool) -> None:
    for v, lb, ub in saved:
        if integral:
            v.domain = pyo.Binary
        v.setlb(lb)
        v.setub(ub)


def _polish(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
            deadline: float, linearise: bool = True) -> bool:
    """Replace the envelope by the exact product w = s * g, keeping the contact schedule.

    With the binaries fixed the only non-convexity left is s * g. First the contact
    points, then the normal forces of the envelope solution are kept (one LP, or QP with
    the cost); if neither has an exact solution, sequential linear programming: the
    product linearised at the current point within a trust radius of s that halves each
    round, each LP minimising the linearisation's violation and followed by the exact
    LP with the new contact points fixed; once that is feasible the solution is exact.
    With the cost, a last QP optimises J with s fixed."""
    binaries = _binaries(m)
    pinned = _fix(binaries, integral=True)
    m.env.deactivate()  # the exact product replaces the envelope: s may leave its piece
    try:
        return _polish_fixed(m, P, session, deadline, linearise)
    finally:
        m.env.activate()
        _unfix(pinned, integral=True)


def _polish_fixed(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
                  deadline: float, linearise: bool) -> bool:
    """The polish with the contact schedule fixed (see ``_polish``)."""
    if P.with_cost:
        _set_quadratic_objective(m, P)
    direct = any(_exact_solve(m, P, session, deadline, name) for name in ("s", "fn"))
    if P.with_cost:
        _restore_linear_objective(m)
    if direct or not linearise:  # direct: the envelope's contact points admit exact torques
        return direct
    m.objective.deactivate()
    m.slack_up = pyo.Var(m.C, m.S, domain=pyo.NonNegativeReals)
    m.slack_down = pyo.Var(m.C, m.S, domain=pyo.NonNegativeReals)
    m.slack_objective = pyo.Objective(expr=sum(m.slack_up[i] + m.slack_down[i]
                                               for i in m.slack_up))
    ok, radius = False, 0.5
    for _ in range(P.options.polish_rounds):
        violation = _linearised_solve(m, P, session, deadline, radius)
        log.debug("polish, product linearised within %.3g of s: violation %s", radius,
                  violation)
        if violation is None:
            break
        if _exact_solve(m, P, session, deadline, "s"):
            ok = True
            break
        radius *= 0.5
    for name in ("slack_objective", "slack_up", "slack_down"):
        m.del_component(name)
    m.objective.activate()
    if ok and P.with_cost:
        _set_quadratic_objective(m, P)
        _exact_solve(m, P, session, deadline, "s")
        _restore_linear_objective(m)
    return ok


def _exact_solve(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
                 deadline: float, fixed_name: str) -> bool:
    """One LP (QP with the cost) with ``fixed_name`` ("s" or "fn") pinned and the exact
    w = s g, now linear; whether it has a solution (if not, the model keeps its values)."""
    pinned = _fix(list(getattr(m, fixed_name).values()), integral=False)
    m.exact = pyo.ConstraintList()
    for c in m.C:
        for t in m.S:
            if fixed_name == "s":  # w = s g with s pinned: linear in the forces
                product = pyo.value(m.s[c, t]) * _normal_moment(m, P, c, t)
            else:  # with the normal forces pinned: linear in s
                product = m.s[c, t] * pyo.value(_normal_moment(m, P, c, t))
            m.exact.add(sum(m.wk[c, t, k] for k in m.K) == product)
    try:
        outcome = _solve_qp(m, session, deadline)
    finally:
        _unfix(pinned, integral=False)
        m.del_component(m.exact)
    return outcome.has_solution


def _normal_moment(m: pyo.ConcreteModel, P: CtoProblem, c: int, t: int) -> Any:  # noqa: N803
    """g of w = s g: facet length times normal force, summed over facets (only the
    touched facet's force is non-zero)."""
    return sum(float(P.facet_length[f]) * m.fn[c, f, t] for f in m.F)


def _linearised_solve(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
                      deadline: float, radius: float) -> float | None:
    """One sequential-linear-programming step on w = s g: the product linearised at the
    loaded point (s0, g0), w = s0 g + g0 s - s0 g0 + slack, with s kept within
    ``radius`` of s0 (the error left is (s - s0)(g - g0), which the shrinking radius
    drives to zero; alternating LPs in s and g, tried before, stall at partial optima).
    Returns the slack left, or None without a solution (the model keeps its values)."""
    saved: Pinned = []
    m.exact = pyo.ConstraintList()
    for c in m.C:
        for t in m.S:
            s0 = float(pyo.value(m.s[c, t]))
            g = _normal_moment(m, P, c, t)
            g0 = float(pyo.value(g))
            var = m.s[c, t]
            saved.append((var, var.lb, var.ub))
            var.setlb(max(var.lb, s0 - radius))
            var.setub(min(var.ub, s0 + radius))
            gap = sum(m.wk[c, t, k] for k in m.K) - (s0 * g + g0 * var - s0 * g0)
            m.exact.add(gap == m.slack_up[c, t] - m.slack_down[c, t])
    try:
        outcome = session.solve(max(deadline - time.perf_counter(), 0.05), rel_gap=1e-6)
    finally:
        _unfix(saved, integral=False)
        m.del_component(m.exact)
    if not outcome.has_solution:
        return None
    return float(sum(pyo.value(m.slack_up[i]) + pyo.value(m.slack_down[i])
                     for i in m.slack_up))


def _set_quadratic_objective(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    m.objective.deactivate()
    if hasattr(m, "qp_objective"):
        m.del_component(m.qp_objective)
    m.qp_objective = pyo.Objective(expr=sum(m.q_weight[i] * m.q[i] ** 2 for i in m.Q)
                                   - m.margin_term)


def _restore_linear_objective(m: pyo.ConcreteModel) -> None:
    if hasattr(m, "qp_objective"):
        m.del_component(m.qp_objective)
    m.objective.activate()


def _cost_value(m: pyo.ConcreteModel, P: CtoProblem) -> float:  # noqa: N803
    """J evaluated exactly (true squares) at the loaded solution."""
    return float(sum(m.q_weight[i] * pyo.value(m.q[i]) ** 2 for i in m.Q)
                 - pyo.value(m.margin_term))


def _add_cuts(m: pyo.ConcreteModel, points: np.ndarray) -> None:
    """Tangent cuts eta_i >= 2 a x_i - a^2 of the squares at the points a."""
    for i, a in enumerate(points):
        if abs(a) > 1e-9:
            m.cuts.add(m.eta[i] >= 2 * a * m.q[i] - a * a)


def _outer_approximation(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
                         deadline: float) -> tuple[SolveOutcome, float | None]:
    """Convex MIQP by outer approximation; returns the best outcome and the lower bound.

    A feasibility MILP first gives a schedule whose QP is the first upper bound and whose
    point seeds the cuts, so the first master is already tight (and an infeasible call is
    proved at the price of a feasibility solve). The best (upper-bound) solution is left
    loaded in the model."""
    scale = np.array([1.0 if m.q_weight[i] == P.options.weight_force else 10.0 for i in m.Q])
    for sign in (-1.0, 1.0):
        _add_cuts(m, sign * scale)
    binaries = _binaries(m)
    first = _feasible_schedule(m, session, deadline)
    if not first.has_solution:
        return first, None
    best_value, best_values = _upper_bound(m, P, session, deadline, binaries)
    bound = None
    for _ in range(P.options.oa_iterations):
        if time.perf_counter() >= deadline:
            break
        master = session.solve(max(deadline - time.perf_counter(), 0.05), rel_gap=1e-5)
        if not master.has_solution:
            break
        if master.status == "optimal" and master.bound is not None:
            bound = master.bound if bound is None else max(bound, master.bound)
        _add_cuts(m, np.array([pyo.value(m.q[i]) for i in m.Q]))
        value, values = _upper_bound(m, P, session, deadline, binaries)
        if value < best_value:
            best_value, best_values = value, values
        gap = _relative_gap(best_value, bound) if np.isfinite(best_value) else None
        log.debug("outer approximation: master %s in %.2f s, bound %s, best %s, gap %s",
                  master.status, master.seconds, bound, best_value, gap)
        if gap is not None and gap <= P.options.mip_gap:
            break
    if best_values is None:
        return SolveOutcome("time_limit", None, None, 0.0), None
    _restore(m, best_values)
    return SolveOutcome("feasible", best_value, bound, 0.0), bound


def _feasible_schedule(m: pyo.ConcreteModel, session: SolverSession, deadline: float
                       ) -> SolveOutcome:
    """Solve the model for feasibility only (the cost switched off)."""
    m.objective.deactivate()
    m.feasibility_objective = pyo.Objective(expr=0.0)
    try:
        return session.solve(max(deadline - time.perf_counter(), 0.05), rel_gap=1.0)
    finally:
        m.del_component(m.feasibility_objective)
        m.objective.activate()


def _upper_bound(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
                 deadline: float, binaries: list[pyo.Var]
                 ) -> tuple[float, dict[int, float | None] | None]:
    """With the loaded schedule fixed, the convex QP: its true J and a snapshot of its
    solution (inf, None without one); tangent cuts are added at its point."""
    pinned = _fix(binaries, integral=True)
    _set_quadratic_objective(m, P)
    try:
        upper = _solve_qp(m, session, deadline)
        if not upper.has_solution:
            return np.inf, None
        _add_cuts(m, np.array([pyo.value(m.q[i]) for i in m.Q]))
        return _cost_value(m, P), _snapshot(m)
    finally:
        _restore_linear_objective(m)
        _unfix(pinned, integral=True)


def _solve_qp(m: pyo.ConcreteModel, session: SolverSession, deadline: float) -> SolveOutcome:
    """Solve with binaries fixed. HiGHS's active-set QP solver sometimes ends in "Solve
    error" (optimal but with ~1e-5 primal infeasibility, cf. ERGO-Code/HiGHS#2973); then
    the LP with the outer-approximation objective is solved instead: its point is just
    as feasible, and the caller evaluates its true J."""
    try:
        return session.solve(max(deadline - time.perf_counter(), 0.05), rel_gap=1e-6)
    except SolverError as exc:
        if not hasattr(m, "qp_objective"):
            raise
        log.debug("QP with binaries fixed failed (%s); solving its linearisation", exc)
    _restore_linear_objective(m)
    return session.solve(max(deadline - time.perf_counter(), 0.05), rel_gap=1e-6)


def _snapshot(m: pyo.ConcreteModel) -> dict[int, float | None]:
    return {id(v): v.value for v in m.component_data_objects(pyo.Var)}


def _restore(m: pyo.ConcreteModel, values: dict[int, float | None]) -> None:
    for v in m.component_data_objects(pyo.Var):
        if id(v) in values and not v.fixed:
            v.set_value(values[id(v)], skip_validation=True)
