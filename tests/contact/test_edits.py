"""The model edits of the contact solve (vimiqp.contact.edits) leave the model exactly as
they found it, on a normal exit and when the block raises; HiGHS's solve error is a
status that the fixed-schedule QP answers with cutting planes, not an exception."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager, contextmanager
from typing import Any

import pyomo.environ as pyo
import pytest

from tests.scenes import lift, square_scenario
from vimiqp.contact import build_model, build_problem
from vimiqp.contact.convex import solve_qp
from vimiqp.contact.edits import (
    envelope_off,
    objective,
    pinned,
    pinned_here,
    slack_variables,
    temporary_cuts,
)
from vimiqp.contact.handles import ModelHandles
from vimiqp.options import PlannerOptions
from vimiqp.solver import SolveOutcome


class _Raised(Exception):
    pass


@pytest.fixture(scope="module")
def handles() -> ModelHandles:
    problem = build_problem(square_scenario(), lift(4), PlannerOptions(mccormick_segments=2),
                            with_cost=True)
    h = build_model(problem)
    for v in h.model.component_data_objects(pyo.Var):
        v.set_value(0.5 if v.lb is None or v.lb < 0.5 else v.lb, skip_validation=True)
    return h


def _state(h: ModelHandles) -> dict[str, Any]:
    """What a caller could leave changed: components and their activation, variables'
    bounds, fixed flags and domains, constraint rows, and the active objective."""
    m = h.model
    return {
        "components": [(c.name, c.active) for c in m.component_objects(descend_into=True)],
        "constraints": [(c.name, c.active, id(c.expr))
                        for c in m.component_data_objects(pyo.Constraint)],
        "variables": [(v.name, v.lb, v.ub, v.fixed, str(v.domain))
                      for v in m.component_data_objects(pyo.Var)],
        "objective": [(o.name, id(o.expr))
                      for o in m.component_data_objects(pyo.Objective, active=True)],
    }


@contextmanager
def _back_to_the_model_objective(h: ModelHandles) -> Iterator[None]:
    """The model's own objective made active again inside a temporary one (the QP's
    fallback to cutting planes)."""
    with objective(h, 0.0), objective(h, h.objective):
        yield


def _s_variables(h: ModelHandles) -> list[pyo.Var]:
    return list(h.contact_point.values())


EDITS: dict[str, Callable[[ModelHandles], AbstractContextManager[Any]]] = {
    "pinned": lambda h: pinned(_s_variables(h), [0.3] * len(_s_variables(h))),
    "pinned within bounds": lambda h: pinned(_s_variables(h), [0.2] * len(_s_variables(h)),
                                             [0.4] * len(_s_variables(h))),
    "pinned binaries, continuous": lambda h: pinned_here(h.free_binaries(), integral=True),
    "objective from an expression": lambda h: objective(h, 0.0),
    "objective of the model, from another": lambda h: _back_to_the_model_objective(h),
    "envelope off": envelope_off,
    "temporary cuts": lambda h: temporary_cuts(h, [h.contact_point[k] <= 0.9
                                                   for k in h.contact_point]),
    "slack variables": slack_variables,
}


@pytest.mark.parametrize("name", sorted(EDITS))
def test_an_edit_that_raises_leaves_the_model_unchanged(handles: ModelHandles,
                                                        name: str) -> None:
    before = _state(handles)
    with pytest.raises(_Raised), EDITS[name](handles):
        assert _state(handles) != before, "the edit changed nothing"
        raise _Raised
    assert _state(handles) == before


@pytest.mark.parametrize("name", sorted(EDITS))
def test_an_edit_leaves_the_model_unchanged_on_a_normal_exit(handles: ModelHandles,
                                                             name: str) -> None:
    before = _state(handles)
    with EDITS[name](handles):
        pass
    assert _state(handles) == before


def test_nested_edits_raising_inside_leave_the_model_unchanged(handles: ModelHandles) -> None:
    """The polish's nesting: binaries pinned, envelope off, slacks, cuts, an objective."""
    before = _state(handles)
    with pytest.raises(_Raised), pinned_here(handles.free_binaries(), integral=True), \
            envelope_off(handles), slack_variables(handles) as slacks, \
            temporary_cuts(handles, [slacks.up[k] <= 1.0 for k in slacks.up]), \
            objective(handles, slacks.total()), objective(handles, handles.objective):
        raise _Raised
    assert _state(handles) == before


class _ErringQp:
    """A session whose QP ends in HiGHS's solve error; its LPs are optimal at J = 0."""

    def __init__(self, h: ModelHandles) -> None:
        self.h = h
        self.degrees: list[int | None] = []

    def solve(self, time_limit: float, rel_gap: float = 1e-4,
              warm_start: bool = False) -> SolveOutcome:
        active = next(self.h.model.component_data_objects(pyo.Objective, active=True))
        degree = active.expr.polynomial_degree()
        self.degrees.append(degree)
        if degree == 2:
            return SolveOutcome("error", None, None, 0.0, "highs ended with error")
        for i in self.h.model.Q:  # the point where the epigraph LP's value is the true J
            self.h.the_cost().q[i].set_value(0.0)
        return SolveOutcome("optimal", -float(pyo.value(self.h.the_cost().margin_term)),
                            None, 0.0)


def test_a_qp_solve_error_falls_back_to_cutting_planes(handles: ModelHandles) -> None:
    session = _ErringQp(handles)
    solve = solve_qp(handles, session, deadline=float("inf"))  # type: ignore[arg-type]
    assert solve.by_cutting_planes and solve.has_solution
    assert session.degrees[0] == 2 and session.degrees[1] in (0, 1)
