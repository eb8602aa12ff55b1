"""The solver adapter (vimiqp.solver) against HiGHS behaviour the contact level relies on."""

from __future__ import annotations

import math

import numpy as np
import pyomo.environ as pyo
import pytest

from tests.scenes import square_scenario as _scenario
from vimiqp.contact import build_model, build_problem
from vimiqp.options import PlannerOptions
from vimiqp.solver import SolverSession


def _carry(steps: int) -> np.ndarray:
    """The square lifted while it drifts and turns: a schedule MILP that takes seconds."""
    u = np.linspace(0.0, 1.0, steps)
    return np.stack([0.1 - 0.3 * u, 0.4 + 0.01 * np.sin(math.pi * u),
                     math.radians(10.0) * np.sin(math.pi * u / 2)], axis=1)


def _pin_facets(model, facets: tuple[int, int]) -> None:  # noqa: ANN001 - a pyomo model
    for (c, f, _t), v in model.T.items():
        value = 1.0 if f == facets[c] else 0.0
        v.setlb(value)
        v.setub(value)


@pytest.mark.slow
def test_time_limit_is_per_solve_not_per_session() -> None:
    """HiGHS's run clock adds up over a session's runs; a later solve must still get its
    own time (it used to stop at once after a long first solve)."""
    options = PlannerOptions(mccormick_segments=1)
    problem = build_problem(_scenario(), _carry(40), options)
    model = build_model(problem).model
    session = SolverSession(model)
    first = session.solve(time_limit=1.0, rel_gap=1e-9)
    assert first.seconds >= 0.9 or first.status == "optimal"
    for v in model.component_data_objects(pyo.Var):
        if v.is_binary():
            v.domain = pyo.Reals  # its LP relaxation: a few hundred simplex iterations
    second = session.solve(time_limit=0.5)
    assert second.status == "optimal"


@pytest.mark.slow
def test_warm_start_gives_a_short_solve_its_incumbent() -> None:
    """The outer approximation restores its best solution after other solves and offers
    it to the next master: HiGHS must start from it (cold, it finds none in 0.3 s)."""
    problem = build_problem(_scenario(), _carry(20), PlannerOptions(mccormick_segments=1))
    model = build_model(problem).model
    session = SolverSession(model)
    _pin_facets(model, (0, 2))  # pinched top and bottom: feasible
    assert session.solve(time_limit=5.0).has_solution
    best = {id(v): v.value for v in model.component_data_objects(pyo.Var)}
    _pin_facets(model, (1, 1))  # both fingers on one side: nothing holds it up
    assert session.solve(time_limit=5.0).status == "infeasible"
    for v in model.T.values():
        v.setlb(0.0)
        v.setub(1.0)
    for v in model.component_data_objects(pyo.Var):
        v.set_value(best[id(v)], skip_validation=True)
    started = session.solve(time_limit=0.3, warm_start=True)
    assert started.has_solution
