"""The exact-torque polish of a solved contact schedule, and the pinning and objective
helpers that the solve loops share.

With every binary fixed the model is convex but for the product w = s g of each finger's
contact point and normal moment (the envelope's only job). The polish replaces the
envelope by that product, made linear by fixing one factor, or by sequential linear
programming when neither factor of the envelope's solution admits exact torques.
"""

from __future__ import annotations

import logging
import time
from typing import Any

import numpy as np
import pyomo.environ as pyo

from vimiqp.contact.problem import CtoProblem
from vimiqp.errors import SolverError
from vimiqp.solver import SolveOutcome, SolverSession

log = logging.getLogger(__name__)

CUTTING_PLANE_ROUNDS = 40  # LPs of the cutting-plane fallback for one fixed-schedule QP
CUTTING_PLANE_GAP = 1e-5  # relative distance of its last LP value to the true J
DESCENT_PENALTY = 1e3  # J per N m of linearisation error in the cost descent's LPs

Pinned = list[tuple[pyo.Var, float | None, float | None]]  # variables and their old bounds
Snapshot = dict[int, float | None]  # variable values by id(variable)


def free_binaries(m: pyo.ConcreteModel) -> list[pyo.Var]:
    return [v for v in m.component_data_objects(pyo.Var) if v.is_binary() and not v.fixed]


def pin(variables: list[pyo.Var], values: list[float]) -> Pinned:
    """Pin variables at values through their bounds, not ``Var.fix()``: the persistent
    solver then only changes column bounds, where fixing would make it rebuild every
    constraint that mentions them (measured: 2/3 of planning time). Undo with ``unfix``."""
    saved: Pinned = []
    for v, value in zip(variables, values, strict=True):
        saved.append((v, v.lb, v.ub))
        v.setlb(value)
        v.setub(value)
    return saved


def fix(variables: list[pyo.Var], integral: bool) -> Pinned:
    """Pin variables at their loaded values (binaries rounded, and made continuous: a QP
    with integer columns is refused, even pinned ones)."""
    values = [float(pyo.value(v)) for v in variables]
    if integral:
        values = [float(round(x)) for x in values]
        for v in variables:
            v.domain = pyo.Reals
    return pin(variables, values)


def unfix(saved: Pinned, integral: bool) -> None:
    for v, lb, ub in saved:
        if integral:
            v.domain = pyo.Binary
        v.setlb(lb)
        v.setub(ub)


def polish(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
            deadline: float) -> bool:
    """Replace the envelope by the exact product w = s * g, keeping the contact schedule.

    With the binaries fixed the only non-convexity left is s * g. First the contact
    points, then the normal forces of the envelope solution are kept (one LP, or QP with
    the cost); if neither has an exact solution, sequential linear programming: the
    product linearised at the current point within a trust radius of s that halves each
    round, each LP minimising the linearisation's violation and followed by the exact
    LP with the new contact points fixed; once that is feasible the solution is exact.
    With the cost, a descent on J over the contact points follows (``_descend_cost``)."""
    binaries = free_binaries(m)
    pinned = fix(binaries, integral=True)
    m.env.deactivate()  # the exact product replaces the envelope: s may leave its piece
    try:
        return _polish_fixed(m, P, session, deadline)
    finally:
        m.env.activate()
        unfix(pinned, integral=True)


def _polish_fixed(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
                  deadline: float) -> bool:
    """The polish with the contact schedule fixed (see ``polish``)."""
    if P.with_cost:
        set_quadratic_objective(m, P)
    direct = any(_exact_solve(m, P, session, deadline, name) for name in ("s", "fn"))
    if P.with_cost:
        restore_linear_objective(m)
    if direct and P.with_cost:
        _descend_cost(m, P, session, deadline)
    if direct:  # the envelope's contact points (or normal forces) admit exact torques
        return direct
    _add_slacks(m, cost_weight=0.0, penalty=1.0)
    ok, radius = False, 0.5
    try:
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
    finally:
        _drop_slacks(m)
    if ok and P.with_cost:
        _descend_cost(m, P, session, deadline)
    return ok


def _add_slacks(m: pyo.ConcreteModel, cost_weight: float, penalty: float) -> None:
    """Slacks of the linearised product and the (inactive) objective that prices them:
    ``penalty`` per N m of error, plus ``cost_weight`` times the model's objective."""
    m.slack_up = pyo.Var(m.C, m.S, domain=pyo.NonNegativeReals)
    m.slack_down = pyo.Var(m.C, m.S, domain=pyo.NonNegativeReals)
    error = sum(m.slack_up[i] + m.slack_down[i] for i in m.slack_up)
    expr = penalty * error + (cost_weight * m.objective.expr if cost_weight else 0.0)
    m.slack_objective = pyo.Objective(expr=expr)
    m.slack_objective.deactivate()


def _drop_slacks(m: pyo.ConcreteModel) -> None:
    for name in ("slack_objective", "slack_up", "slack_down"):
        m.del_component(name)


def _exact_cost(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
                deadline: float) -> bool:
    """J's QP with the loaded contact points fixed (exact torques)."""
    set_quadratic_objective(m, P)
    try:
        return _exact_solve(m, P, session, deadline, "s")
    finally:
        restore_linear_objective(m)


def _descend_cost(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
                  deadline: float) -> None:
    """Lower J from an exact solution by moving the contact points: the product
    linearised within a trust radius of s, J's epigraph plus a heavy price on the
    linearisation's error as the LP objective; a step is kept only if the exact QP with
    its contact points lowers J, else the radius halves. The sequential LP that found
    the exact solution only minimised the error, so its J can be far off (seen: 139
    where the envelope's was 27)."""
    _exact_cost(m, P, session, deadline)
    best, kept = cost_value(m, P), snapshot(m)
    start, radius = best, 0.25
    _add_slacks(m, cost_weight=1.0, penalty=DESCENT_PENALTY)
    try:
        for _ in range(P.options.polish_rounds):
            if time.perf_counter() >= deadline:
                break
            add_cuts_here(m)
            stepped = _linearised_solve(m, P, session, deadline, radius) is not None
            if stepped and _exact_cost(m, P, session, deadline) \
                    and cost_value(m, P) < best - 1e-9 * max(abs(best), 1.0):
                best, kept = cost_value(m, P), snapshot(m)
            else:
                restore_values(m, kept)
                radius *= 0.5
    finally:
        _drop_slacks(m)
        restore_values(m, kept)
    log.debug("cost descent over the contact points: J %.6g -> %.6g", start, best)


def snapshot(m: pyo.ConcreteModel) -> Snapshot:
    """The values of every variable of ``m`` (by id), to put back with ``restore_values``."""
    return {id(v): v.value for v in m.component_data_objects(pyo.Var)}


def restore_values(m: pyo.ConcreteModel, values: Snapshot) -> None:
    for v in m.component_data_objects(pyo.Var):
        if id(v) in values and not v.fixed:
            v.set_value(values[id(v)], skip_validation=True)


def _exact_solve(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
                 deadline: float, fixed_name: str) -> bool:
    """One LP (QP with the cost) with ``fixed_name`` ("s" or "fn") pinned and the exact
    w = s g, now linear; whether it has a solution (if not, the model keeps its values)."""
    pinned = fix(list(getattr(m, fixed_name).values()), integral=False)
    m.exact = pyo.ConstraintList()
    for c in m.C:
        for t in m.S:
            if fixed_name == "s":  # w = s g with s pinned: linear in the forces
                product = pyo.value(m.s[c, t]) * _normal_moment(m, P, c, t)
            else:  # with the normal forces pinned: linear in s
                product = m.s[c, t] * pyo.value(_normal_moment(m, P, c, t))
            m.exact.add(sum(m.wk[c, t, k] for k in m.K) == product)
    try:
        outcome = solve_qp(m, P, session, deadline)
    finally:
        unfix(pinned, integral=False)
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
    m.objective.deactivate()
    m.slack_objective.activate()
    try:
        outcome = session.solve(max(deadline - time.perf_counter(), 0.05), rel_gap=1e-6)
    finally:
        m.slack_objective.deactivate()
        m.objective.activate()
        unfix(saved, integral=False)
        m.del_component(m.exact)
    if not outcome.has_solution:
        return None
    return float(sum(pyo.value(m.slack_up[i]) + pyo.value(m.slack_down[i])
                     for i in m.slack_up))


def set_quadratic_objective(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    m.objective.deactivate()
    if hasattr(m, "qp_objective"):
        m.del_component(m.qp_objective)
    m.qp_objective = pyo.Objective(expr=sum(m.q_weight[i] * m.q[i] ** 2 for i in m.Q)
                                   - m.margin_term)


def restore_linear_objective(m: pyo.ConcreteModel) -> None:
    if hasattr(m, "qp_objective"):
        m.del_component(m.qp_objective)
    m.objective.activate()


def cost_value(m: pyo.ConcreteModel, P: CtoProblem) -> float:  # noqa: N803
    """J evaluated exactly (true squares) at the loaded solution."""
    return float(sum(m.q_weight[i] * pyo.value(m.q[i]) ** 2 for i in m.Q)
                 - pyo.value(m.margin_term))


def solve_qp(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
             deadline: float) -> SolveOutcome:
    """Solve with binaries fixed (the QP of J when the model has one, else as it stands).

    HiGHS's active-set QP solver sometimes ends in "Solve error" (optimal but with ~1e-5
    primal infeasibility, cf. ERGO-Code/HiGHS#2973) or cycles until its iteration limit at
    its feasible start; then the same convex problem is solved by cutting planes."""
    if not hasattr(m, "qp_objective"):
        return session.solve(max(deadline - time.perf_counter(), 0.05), rel_gap=1e-6)
    try:
        outcome = session.solve(max(deadline - time.perf_counter(), 0.05), rel_gap=1e-6)
        if outcome.status == "optimal" or not outcome.has_solution:
            return outcome
        log.debug("QP with binaries fixed stopped early; solving it by cutting planes")
    except SolverError as exc:
        log.debug("QP with binaries fixed failed (%s); solving it by cutting planes", exc)
    restore_linear_objective(m)
    return _cutting_planes(m, P, session, deadline)


def _cutting_planes(m: pyo.ConcreteModel, P: CtoProblem, session: SolverSession,  # noqa: N803
                    deadline: float) -> SolveOutcome:
    """Kelley's method on J: LPs with the epigraph objective, tangent cuts added at each
    point, until the LP value is within ``CUTTING_PLANE_GAP`` of the true J there (a
    single LP, as before, stopped far from the optimum: J 139 against 27 on a carry)."""
    outcome = session.solve(max(deadline - time.perf_counter(), 0.05), rel_gap=1e-6)
    for _ in range(CUTTING_PLANE_ROUNDS):
        if not outcome.has_solution or outcome.objective is None \
                or time.perf_counter() >= deadline:
            break
        true = cost_value(m, P)
        if true - outcome.objective <= CUTTING_PLANE_GAP * max(abs(true), 1.0):
            break
        add_cuts_here(m)
        outcome = session.solve(max(deadline - time.perf_counter(), 0.05), rel_gap=1e-6)
    return outcome


def add_cuts_here(m: pyo.ConcreteModel) -> None:
    """Tangent cuts of J's squares at the loaded solution."""
    add_cuts(m, np.array([pyo.value(m.q[i]) for i in m.Q]))


def add_cuts(m: pyo.ConcreteModel, points: np.ndarray) -> None:
    """Tangent cuts eta_i >= 2 a x_i - a^2 z_i of the squares at the points a: z_i is
    the term's indicator (perspective cut, valid because x_i = 0 when z_i = 0), else 1."""
    for i, a in enumerate(points):
        if abs(a) > 1e-9:
            z = m.q_indicator[i]
            m.cuts.add(m.eta[i] >= 2 * a * m.q[i] - a * a * (1 if z is None else z))
