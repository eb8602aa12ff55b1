"""The convex problem left once the contact schedule is fixed: J's QP, solved by HiGHS's
QP solver or, when that fails, by cutting planes on J's epigraph.

Shared by the outer approximation (``vimiqp.contact.optimise``, its upper bounds) and
the exact-torque polish (``vimiqp.contact.polish``).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Any

import pyomo.environ as pyo

from vimiqp.contact.edits import keep_tangent_cuts_here, objective
from vimiqp.contact.handles import ModelHandles
from vimiqp.solver import SolveOutcome, SolverSession

log = logging.getLogger(__name__)

CUTTING_PLANE_ROUNDS = 40  # LPs of the cutting-plane fallback for one fixed-schedule QP
CUTTING_PLANE_GAP = 1e-5  # relative distance of its last LP value to the true J
FIXED_GAP = 1e-6  # relative gap of every solve with the schedule fixed
MIN_SOLVE_TIME = 0.05  # s: a solve started at the deadline still gets this long


@dataclass(frozen=True)
class FixedSolve:
    """A solve with the schedule fixed, and whether HiGHS's QP solver failed on it so
    that cutting planes solved it instead."""

    outcome: SolveOutcome
    by_cutting_planes: bool = False

    @property
    def has_solution(self) -> bool:
        return self.outcome.has_solution


def time_left(deadline: float) -> float:
    """Seconds to give a solve that should end by ``deadline`` (perf_counter s)."""
    return max(deadline - time.perf_counter(), MIN_SOLVE_TIME)


def quadratic_cost(h: ModelHandles) -> Any:
    """J with true squares: sum_i weight_i q_i^2 - margin (an expression)."""
    cost = h.the_cost()
    return sum(cost.weight[i] * cost.q[i] ** 2 for i in h.model.Q) - cost.margin_term


def cost_value(h: ModelHandles) -> float:
    """J evaluated exactly (true squares) at the loaded solution."""
    cost = h.the_cost()
    return float(sum(cost.weight[i] * pyo.value(cost.q[i]) ** 2 for i in h.model.Q)
                 - pyo.value(cost.margin_term))


def fixed_solve(h: ModelHandles, session: SolverSession, deadline: float,
                quadratic: bool, by_cutting_planes: bool = False) -> FixedSolve:
    """Solve with the schedule fixed: J's QP if ``quadratic``, else the model's own
    objective (J's epigraph with its cuts, or zero for feasibility)."""
    if quadratic:
        return solve_qp(h, session, deadline, by_cutting_planes)
    return FixedSolve(session.solve(time_left(deadline), rel_gap=FIXED_GAP))


def solve_qp(h: ModelHandles, session: SolverSession, deadline: float,
             by_cutting_planes: bool = False) -> FixedSolve:
    """J's QP with the schedule fixed.

    HiGHS's active-set QP solver sometimes ends in "Solve error" (optimal but with ~1e-5
    primal infeasibility, cf. ERGO-Code/HiGHS#2973) or cycles until its iteration limit at
    its feasible start; then the same convex problem is solved by cutting planes. With
    ``by_cutting_planes`` it is solved so from the start: the whole plan's QP (53 steps of
    the unpeg) took HiGHS's QP solver its 10,000 iterations, 24 s, where an LP takes
    0.13 s (``options.qp_by_cutting_planes``)."""
    if by_cutting_planes:
        return FixedSolve(_cutting_planes(h, session, deadline), by_cutting_planes=True)
    with objective(h, quadratic_cost(h)):
        outcome = session.solve(time_left(deadline), rel_gap=FIXED_GAP)
    if outcome.status == "optimal":
        return FixedSolve(outcome)
    if outcome.status == "error":
        log.debug("QP with binaries fixed failed (%s); solving it by cutting planes",
                  outcome.reason)
    elif not outcome.has_solution:
        return FixedSolve(outcome)  # infeasible, or out of time
    else:
        log.debug("QP with binaries fixed stopped early; solving it by cutting planes")
    return FixedSolve(_cutting_planes(h, session, deadline), by_cutting_planes=True)


def _cutting_planes(h: ModelHandles, session: SolverSession, deadline: float
                    ) -> SolveOutcome:
    """Kelley's method on J: LPs with the epigraph objective, tangent cuts added at each
    point, until the LP value is within ``CUTTING_PLANE_GAP`` of the true J there (a
    single LP, as before, stopped far from the optimum: J 139 against 27 on a carry)."""
    outcome = session.solve(time_left(deadline), rel_gap=FIXED_GAP)
    for _ in range(CUTTING_PLANE_ROUNDS):
        if not outcome.has_solution or outcome.objective is None:
            break
        true = cost_value(h)
        if true - outcome.objective <= CUTTING_PLANE_GAP * max(abs(true), 1.0):
            break
        keep_tangent_cuts_here(h)
        outcome = session.solve(time_left(deadline), rel_gap=FIXED_GAP)
    return outcome
