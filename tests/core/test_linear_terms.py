"""``linear_terms`` gives what pyomo's ``generate_standard_repn`` gives, bit for bit and
in the same order, on every row of the contact models and on hand-made expressions; it
declines (None) what it does not cover."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pyomo.environ as pyo
import pytest
from pyomo.repn import generate_standard_repn

from tests.scenes import lift, pivot, square_scenario
from vimiqp.contact import build_model, build_problem
from vimiqp.finger_limits import FingerLimits, FingerOrder
from vimiqp.options import PlannerOptions
from vimiqp.scenario import Fingers
from vimiqp.solver.linear_terms import linear_terms


def _repn(expr: object) -> tuple[list[int], list[float], float]:
    repn = generate_standard_repn(expr, quadratic=False)
    assert repn.nonlinear_expr is None
    return ([id(v) for v in repn.linear_vars], [float(a) for a in repn.linear_coefs],
            float(repn.constant))


def _fast(expr: object) -> tuple[list[int], list[float], float]:
    got = linear_terms(expr)
    assert got is not None
    variables, coefficients, constant = got
    return [id(v) for v in variables], [float(a) for a in coefficients], float(constant)


def _bodies(model: pyo.ConcreteModel) -> list[object]:
    return [c.to_bounded_expression(evaluate_bounds=True)[1]
            for c in model.component_data_objects(pyo.Constraint, active=True)]


def _limited_scenario():  # type: ignore[no-untyped-def]
    workspaces = (((-1.0, 0.0), (0.3, 0.0), (0.3, 1.0), (-1.0, 1.0)),
                  ((-0.3, 0.0), (1.0, 0.0), (1.0, 1.0), (-0.3, 1.0)))
    limits = FingerLimits(workspaces=workspaces, max_speed=1.5, separation=(0.05, 0.6),
                          order=FingerOrder(axis=(1.0, 0.0), slack=0.2))
    return dataclasses.replace(square_scenario(), fingers=Fingers(2, 10.0, limits))


@pytest.mark.parametrize("case", ["lift with cost", "pivot", "limits"])
def test_every_row_of_a_contact_model_matches_pyomos_repn(case: str) -> None:
    scenario, poses, cost = {
        "lift with cost": (square_scenario(), lift(12), True),
        "pivot": (square_scenario(), pivot(8), False),
        "limits": (_limited_scenario(), lift(10), False),
    }[case]
    model = build_model(build_problem(scenario, poses, PlannerOptions(), with_cost=cost)).model
    bodies = _bodies(model)
    assert len(bodies) > 500
    for body in bodies:
        assert _fast(body) == _repn(body)
    # fixed variables become constants of the rows that mention them, in both
    variables = list(model.component_data_objects(pyo.Var))
    for k, v in enumerate(variables[::5]):
        v.fix(0.0 if v.is_binary() else 0.01 * (k % 7) - 0.02)
    for body in _bodies(model):
        assert _fast(body) == _repn(body)


def test_hand_made_expressions_match_pyomos_repn() -> None:
    m = pyo.ConcreteModel()
    m.x = pyo.Var(range(4))
    m.p = pyo.Param(initialize=2.5, mutable=True)
    m.e = pyo.Expression(expr=3 * m.x[0] - m.x[1] / 4)
    m.x[3].fix(1.75)
    # a sum in which x[0] cancels: pyomo drops it there, so it comes after x[1] below
    m.cancels = pyo.Expression(expr=m.x[0] + 0.5 * (m.x[1] + m.x[2]) - m.x[0])
    cases = [
        m.x[0] + 2 * m.x[1] - m.x[0] + 0.1,  # a coefficient that cancels: dropped
        -(m.x[0] - 3 * (m.x[1] + m.x[2] * 0.5)) + m.p * m.x[2],
        (m.x[0] + m.x[1]) / 3 + m.e - 2 * m.e + m.x[3] * 4,
        m.p * (m.x[1] + 0.3) - m.x[3] + 7,
        sum(0.1 * k * m.x[k % 3] for k in range(9)) + m.x[3],
        pyo.quicksum([m.x[0], m.x[1]], linear=True) * 2 - m.x[2],
        0 * m.x[0] + m.x[1],
        m.x[3] * 2.0,  # only a fixed variable: a constant
        m.x[2] + m.cancels + m.x[0],
    ]
    for expr in cases:
        assert _fast(expr) == _repn(expr), str(expr)


def test_what_it_does_not_cover_goes_to_pyomo() -> None:
    m = pyo.ConcreteModel()
    m.x = pyo.Var(range(2))
    for expr in (m.x[0] * m.x[1] + 1, m.x[0] ** 2, pyo.sin(m.x[0]) + m.x[1],
                 m.x[0] / m.x[1]):
        assert linear_terms(expr) is None


def test_a_constant_body_is_its_value() -> None:
    m = pyo.ConcreteModel()
    m.x = pyo.Var(initialize=2.0)
    m.x.fix()
    assert linear_terms(3 * m.x + 1) == ([], [], 7.0)
    assert linear_terms(np.float64(math.pi)) == ([], [], math.pi)
