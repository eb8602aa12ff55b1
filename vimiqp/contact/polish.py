"""The exact-torque polish of a solved contact schedule.

With every binary fixed the model is convex but for the product w = s g of each finger's
contact point and normal moment (the envelope's only job). The polish replaces the
envelope by that product, made linear by fixing one factor, or by sequential linear
programming when neither factor of the envelope's solution admits exact torques. Every
change to the model goes through ``vimiqp.contact.edits`` and is undone on return.
"""

from __future__ import annotations

import logging
from typing import Any, Literal

import pyomo.environ as pyo

from vimiqp.contact.convex import FixedSolve, cost_value, fixed_solve, time_left
from vimiqp.contact.edits import (
    Slacks,
    envelope_off,
    keep_tangent_cuts_here,
    objective,
    pinned,
    pinned_here,
    restore_values,
    slack_variables,
    snapshot,
    temporary_cuts,
)
from vimiqp.contact.handles import ModelHandles
from vimiqp.contact.problem import CtoProblem
from vimiqp.solver import SolverSession

log = logging.getLogger(__name__)

DESCENT_PENALTY = 1e3  # J per N m of linearisation error in the cost descent's LPs
SLP_RADIUS = 0.5  # first trust radius of s (0..1 along the facet) when seeking exact torques
DESCENT_RADIUS = 0.25  # first trust radius of s in the cost descent
LINEARISED_GAP = 1e-6  # relative gap of the sequential LPs

Factor = Literal["s", "fn"]  # the factor of w = s g held at its loaded value


def polish(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
           deadline: float) -> bool:
    """Replace the envelope by the exact product w = s * g, keeping the contact schedule;
    whether that succeeded (the exact solution is then loaded).

    With the binaries fixed the only non-convexity left is s * g. First the contact
    points, then the normal forces of the envelope solution are kept (one LP, or QP with
    the cost); if neither has an exact solution, sequential linear programming
    (``_sequential_lp``). With the cost, a descent on J over the contact points follows
    (``_descend_cost``). The model is left as it was."""
    with pinned_here(h.free_binaries(), integral=True), envelope_off(h):
        exact = _keep_one_factor(h, P, session, deadline)
        if not exact:
            exact = _sequential_lp(h, P, session, deadline)
        if exact and P.with_cost:
            _descend_cost(h, P, session, deadline)
        return exact


def _keep_one_factor(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                     deadline: float) -> bool:
    """The exact LP (QP with the cost) with the envelope's contact points kept, then with
    its normal forces kept; whether one has a solution (the first that does is loaded)."""
    quadratic = P.with_cost
    for factor in ("s", "fn"):
        solve = _exact_solve(h, P, session, deadline, factor, quadratic)
        if solve.has_solution:
            return True
        if solve.by_cutting_planes:
            # HiGHS's QP solver just failed on this schedule: the next solve is the LP
            # on J's epigraph (with the cuts so far), not the QP again.
            quadratic = False
    return False


def _sequential_lp(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                   deadline: float) -> bool:
    """The product linearised at the current point within a trust radius of s that
    halves each round, each LP minimising the linearisation's violation and followed by
    the exact LP with the new contact points fixed; once that is feasible the solution
    is exact. Whether it became so within ``polish_rounds`` rounds."""
    radius = SLP_RADIUS
    with slack_variables(h) as slacks:
        goal = _slack_goal(h, slacks, cost_weight=0.0, penalty=1.0)
        for _ in range(P.options.polish_rounds):
            violation = _linearised_solve(h, P, session, deadline, radius, slacks, goal)
            log.debug("polish, product linearised within %.3g of s: violation %s", radius,
                      violation)
            if violation is None:
                return False
            if _exact_solve(h, P, session, deadline, "s", quadratic=False).has_solution:
                return True
            radius *= 0.5
    return False


def _slack_goal(h: ModelHandles, slacks: Slacks, cost_weight: float, penalty: float) -> Any:
    """``penalty`` per N m of linearisation error, plus ``cost_weight`` times the model's
    objective (J's epigraph)."""
    return penalty * slacks.total() + (cost_weight * h.objective.expr if cost_weight else 0.0)


def _descend_cost(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                  deadline: float) -> None:
    """Lower J from an exact solution by moving the contact points: the product
    linearised within a trust radius of s, J's epigraph plus a heavy price on the
    linearisation's error as the LP objective; a step is kept only if the exact QP with
    its contact points lowers J, else the radius halves. The sequential LP that found
    the exact solution only minimised the error, so its J can be far off (seen: 139
    where the envelope's was 27). The best exact solution is left loaded."""
    _exact_solve(h, P, session, deadline, "s", quadratic=True)
    best, kept = cost_value(h), snapshot(h)
    start, radius = best, DESCENT_RADIUS
    with slack_variables(h) as slacks:
        goal = _slack_goal(h, slacks, cost_weight=1.0, penalty=DESCENT_PENALTY)
        for _ in range(P.options.polish_rounds):
            keep_tangent_cuts_here(h)
            if _lowered_cost(h, P, session, deadline, radius, slacks, goal, best):
                best, kept = cost_value(h), snapshot(h)
            else:
                restore_values(h, kept)
                radius *= 0.5
    restore_values(h, kept)
    log.debug("cost descent over the contact points: J %.6g -> %.6g", start, best)


def _lowered_cost(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                  deadline: float, radius: float, slacks: Slacks, goal: Any,
                  best: float) -> bool:
    """One descent step: the linearised LP, then the exact QP at its contact points;
    whether both solved and J fell below ``best`` (the step's solution is then loaded)."""
    if _linearised_solve(h, P, session, deadline, radius, slacks, goal) is None:
        return False
    if not _exact_solve(h, P, session, deadline, "s", quadratic=True).has_solution:
        return False
    return cost_value(h) < best - 1e-9 * max(abs(best), 1.0)


def _exact_solve(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                 deadline: float, factor: Factor, quadratic: bool) -> FixedSolve:
    """One LP (J's QP if ``quadratic``) with ``factor`` pinned at its loaded value and the
    exact w = s g, now linear (if it has no solution, the model keeps its values)."""
    held = h.contact_point if factor == "s" else h.normal_force
    variables = list(held.values())
    with pinned_here(variables), temporary_cuts(h, _exact_rows(h, P, factor)):
        return fixed_solve(h, session, deadline, quadratic,
                           by_cutting_planes=P.options.qp_by_cutting_planes)


def _exact_rows(h: ModelHandles, P: CtoProblem, factor: Factor) -> list[Any]:  # noqa: N803
    """sum_k wk = s g per (finger, step), with ``factor`` taken at its loaded value."""
    m, s = h.model, h.contact_point
    rows = []
    for c in m.C:
        for t in m.S:
            if factor == "s":  # w = s g with s pinned: linear in the forces
                product = pyo.value(s[c, t]) * _normal_moment(h, P, c, t)
            else:  # with the normal forces pinned: linear in s
                product = s[c, t] * pyo.value(_normal_moment(h, P, c, t))
            rows.append(sum(h.envelope_product[c, t, k] for k in m.K) == product)
    return rows


def _normal_moment(h: ModelHandles, P: CtoProblem, c: int, t: int) -> Any:  # noqa: N803
    """g of w = s g (N m): facet length times normal force, summed over facets (only the
    touched facet's force is non-zero)."""
    return sum(float(P.facet_length[f]) * h.normal_force[c, f, t] for f in h.model.F)


def _linearised_solve(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                      deadline: float, radius: float, slacks: Slacks, goal: Any
                      ) -> float | None:
    """One sequential-linear-programming step on w = s g: the product linearised at the
    loaded point (s0, g0), w = s0 g + g0 s - s0 g0 + slack, with s kept within
    ``radius`` of s0 (the error left is (s - s0)(g - g0), which the shrinking radius
    drives to zero; alternating LPs in s and g, tried before, stall at partial optima),
    minimising ``goal``. Returns the slack left (N m), or None without a solution (the
    model then keeps its values)."""
    m, s = h.model, h.contact_point
    points = [(c, t) for c in m.C for t in m.S]
    s0 = {i: float(pyo.value(s[i])) for i in points}
    rows = [_linearised_row(h, P, slacks, c, t, s0[c, t]) for c, t in points]
    lower = [max(s[i].lb, s0[i] - radius) for i in points]
    upper = [min(s[i].ub, s0[i] + radius) for i in points]
    with pinned([s[i] for i in points], lower, upper), temporary_cuts(h, rows), \
            objective(h, goal):
        outcome = session.solve(time_left(deadline), rel_gap=LINEARISED_GAP)
    return slacks.value() if outcome.has_solution else None


def _linearised_row(h: ModelHandles, P: CtoProblem, slacks: Slacks, c: int, t: int,  # noqa: N803
                    s0: float) -> Any:
    """sum_k wk - (s0 g + g0 s - s0 g0) = slack_up - slack_down at finger c, step t."""
    g = _normal_moment(h, P, c, t)
    g0 = float(pyo.value(g))
    var = h.contact_point[c, t]
    gap = sum(h.envelope_product[c, t, k] for k in h.model.K) - (s0 * g + g0 * var - s0 * g0)
    return gap == slacks.up[c, t] - slacks.down[c, t]
