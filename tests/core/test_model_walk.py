"""vimiqp.solver.model_walk reads a built contact model as pyomo's own accessors do: the
same data objects in the same order (the columns' and rows' order, which HiGHS's runs
depend on), and the same bounds and integrality, under every kind of edit the solve
loops make."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import ExitStack, contextmanager

import numpy as np
import pyomo.environ as pyo
import pytest

from tests.scenes import lift, square_scenario
from vimiqp.contact import build_model, build_problem
from vimiqp.contact.edits import envelope_off, pinned, slack_variables, temporary_cuts
from vimiqp.contact.handles import ModelHandles
from vimiqp.options import PlannerOptions
from vimiqp.solver.compiled import INF
from vimiqp.solver.model_walk import column_data, data_objects


@pytest.fixture(scope="module")
def handles() -> ModelHandles:
    problem = build_problem(square_scenario(), lift(4), PlannerOptions(mccormick_segments=2),
                            with_cost=True)
    return build_model(problem)


@contextmanager
def _edited(h: ModelHandles, edit: str) -> Iterator[None]:
    """The model under one of the solve loops' edits (vimiqp.contact.edits)."""
    m = h.model
    with ExitStack() as stack:
        if edit == "envelope off":
            stack.enter_context(envelope_off(h))
        elif edit == "cuts and slacks":
            slacks = stack.enter_context(slack_variables(h))
            stack.enter_context(temporary_cuts(h, [slacks.total() >= 0, m.s[0, 1] <= 0.7]))
        elif edit == "binaries pinned, made real":
            binaries = [v for v in m.component_data_objects(pyo.Var) if v.is_binary()][:9]
            stack.enter_context(pinned(binaries, [1.0] * len(binaries), continuous=True))
        elif edit == "bounds pinned":
            stack.enter_context(pinned([m.s[0, 1], m.s[1, 2]], [0.25, 0.5], [0.75, 0.5]))
        yield


def _reference_columns(variables: list) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """What pyomo's ``bounds`` and ``is_integer`` give, in HiGHS's terms."""
    lower = [-INF if v.bounds[0] is None else v.bounds[0] for v in variables]
    upper = [INF if v.bounds[1] is None else v.bounds[1] for v in variables]
    return np.array(lower), np.array(upper), np.array([v.is_integer() for v in variables])


EDITS = ["none", "envelope off", "cuts and slacks", "binaries pinned, made real",
         "bounds pinned"]


@pytest.mark.parametrize("edit", EDITS)
def test_the_walk_finds_pyomos_objects_in_pyomos_order(handles: ModelHandles,
                                                       edit: str) -> None:
    m = handles.model
    with _edited(handles, edit):
        for ctype, active in [(pyo.Var, None), (pyo.Constraint, True), (pyo.Constraint, None)]:
            mine = data_objects(m, ctype, active=active)
            theirs = list(m.component_data_objects(ctype, active=active))
            assert [id(d) for d in mine] == [id(d) for d in theirs]
    assert len(data_objects(m, pyo.Constraint, active=True)) > 100  # a real model was read


@pytest.mark.parametrize("edit", EDITS)
def test_column_data_are_pyomos_bounds_and_integrality(handles: ModelHandles,
                                                       edit: str) -> None:
    with _edited(handles, edit):
        variables = list(handles.model.component_data_objects(pyo.Var))
        lower, upper, integer = column_data(variables, INF)
        want_lower, want_upper, want_integer = _reference_columns(variables)
    np.testing.assert_array_equal(lower, want_lower)
    np.testing.assert_array_equal(upper, want_upper)
    np.testing.assert_array_equal(integer.astype(bool), want_integer)
    if edit != "binaries pinned, made real":
        assert integer.sum() > 0  # the binaries are read as integers


def test_bounds_that_are_not_plain_numbers_are_read_through_pyomo() -> None:
    """A parameter's bound, an infinite one, and a domain tighter than the bound."""
    m = pyo.ConcreteModel()
    m.p = pyo.Param(initialize=2.5, mutable=True)
    m.x = pyo.Var(bounds=(m.p, float("inf")))
    m.y = pyo.Var(domain=pyo.NonNegativeReals, bounds=(-3.0, 4))
    m.z = pyo.Var(domain=pyo.Binary)
    lower, upper, integer = column_data([m.x, m.y, m.z], INF)
    assert lower.tolist() == [2.5, 0.0, 0.0]
    assert upper.tolist() == [INF, 4.0, 1.0]
    assert integer.tolist() == [0, 0, 1]
    m.p = 3.0  # a mutable parameter: read again, not cached
    assert column_data([m.x], INF)[0].tolist() == [3.0]
