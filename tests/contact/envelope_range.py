"""The envelope tests' scene and probe (test_envelope_refinement.py,
test_log_envelope.py): the 0.2 m square of tests/scenes.py lifted in the air by two
fingers, and the torque envelope's range at one contact point."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import pyomo.environ as pyo

from tests.scenes import lift, square_scenario
from vimiqp.contact import build_model, build_problem
from vimiqp.contact.problem import CtoProblem
from vimiqp.options import PlannerOptions
from vimiqp.solver import SolverSession


def lifted_square(options: PlannerOptions, breaks: tuple[float, ...] = ()) -> CtoProblem:
    """The square lifted 6 steps with ``options``, its envelope cut at ``breaks``."""
    problem = build_problem(square_scenario(), lift(6), options)
    return replace(problem, envelope_breaks=breaks)


def envelope_w_range(problem: CtoProblem, s: float, force: float) -> tuple[float, float]:
    """The least and greatest w (N m) that ``problem``'s envelope (CT2) allows with finger
    0 on facet 0 at ``s`` pushing ``force`` (N) at the first optimised step, only the
    envelope's rows active. Its binaries are free to choose the piece, so this is the
    relaxation once they are integral; exact, w = s g with g = |b - a| force."""
    m = build_model(problem).model
    t = problem.first_step
    for con in m.component_objects(pyo.Constraint, active=True):
        if con.local_name != "env":
            con.deactivate()
    m.s[0, t].fix(s)
    for f in m.F:
        m.T[0, f, t].fix(1 if f == 0 else 0)
        m.fn[0, f, t].fix(force if f == 0 else 0.0)
    return extremes(m, sum(m.wk[0, t, k] for k in m.K))


def extremes(m: pyo.ConcreteModel, expr: Any) -> tuple[float, float]:
    """The least and greatest value of ``expr`` over ``m``'s active rows (each proven
    optimal); the model's own objective is left deactivated."""
    ends = []
    for sense in (pyo.minimize, pyo.maximize):
        m.objective.deactivate()
        m.spread = pyo.Objective(expr=expr, sense=sense)
        assert SolverSession(m).solve(time_limit=30.0, rel_gap=1e-9).status == "optimal"
        ends.append(float(pyo.value(expr)))
        m.del_component(m.spread)
    return ends[0], ends[1]
