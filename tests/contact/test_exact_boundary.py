"""The exact torque of a finger that sticks on from the window's boundary
(``add_exact_from_boundary``): its contact point is the boundary's s0, so its torque's
moment w is s0 g, where the envelope alone (CT2) allows a range about it. A finger that
let go on the way gets the envelope again: there the cut must not bind."""

from __future__ import annotations

import numpy as np
import pyomo.environ as pyo
import pytest

from tests.contact.envelope_range import extremes
from tests.scenes import lift, square_scenario
from vimiqp.contact import build_model, build_problem
from vimiqp.contact.problem import CtoProblem, FingerBoundary
from vimiqp.options import PlannerOptions

S0 = 0.37  # finger 0's point on facet 0 at the boundary: inside the one piece, not at an end
FORCE = 2.0  # N, its normal force at every step examined
FIRST = 2  # the first optimised step


def _problem(exact: bool) -> CtoProblem:
    """The lifted square's window from step 2, finger 0 on facet 0 at S0 before it; the
    one-piece envelope, where the McCormick error is largest."""
    options = PlannerOptions(mccormick_segments=1, exact_boundary_torque=exact)
    boundary = FingerBoundary(positions=np.zeros((2, 2)), positions_before=np.zeros((2, 2)),
                              facet=(0, None), s=(S0, 0.5))
    return build_problem(square_scenario(), lift(6), options, first_step=FIRST,
                         boundary=boundary)


def _w_ranges(problem: CtoProblem, touching: tuple[bool, ...]) -> list[tuple[float, float]]:
    """The least and greatest w (N m) at each of the steps FIRST.. that ``touching`` names,
    finger 0 on facet 0 at S0 pushing FORCE where it touches (elsewhere off contact, s
    free); only the envelope's rows and
    the cut active."""
    m = build_model(problem).model
    for con in m.component_objects(pyo.Constraint, active=True):
        if con.local_name not in ("env", "exact_chain"):
            con.deactivate()
    steps = [FIRST + i for i in range(len(touching))]
    for t, on in zip(steps, touching, strict=True):
        if on:  # off contact the envelope keeps s at its low end
            m.s[0, t].fix(S0)
        for f in m.F:
            m.T[0, f, t].fix(1 if on and f == 0 else 0)
            m.fn[0, f, t].fix(FORCE if on and f == 0 else 0.0)
    return [extremes(m, sum(m.wk[0, t, k] for k in m.K)) for t in steps]


def _exact(problem: CtoProblem) -> float:
    """w = s0 g, g = |b - a| FORCE (facet 0's length)."""
    return S0 * float(problem.facet_length[0]) * FORCE


def test_a_finger_sticking_on_from_the_boundary_has_its_exact_torque() -> None:
    problem = _problem(exact=True)
    for low, high in _w_ranges(problem, (True, True, True)):
        assert low == pytest.approx(_exact(problem), abs=1e-9)
        assert high == pytest.approx(_exact(problem), abs=1e-9)


def test_without_the_cut_the_envelope_leaves_a_range_about_it() -> None:
    problem = _problem(exact=False)
    (low, high), = _w_ranges(problem, (True,))
    assert low < _exact(problem) - 0.05 and high > _exact(problem) + 0.05


def test_after_letting_go_the_finger_gets_the_envelope_again() -> None:
    """Off at step 3 and back at step 4 (at S0 again, as fixed above): step 4's point
    is no longer known from the boundary, so the cut must leave it the envelope's range."""
    problem = _problem(exact=True)
    first, off, back = _w_ranges(problem, (True, False, True))
    assert first[0] == pytest.approx(first[1], abs=1e-9)
    assert off == (pytest.approx(0.0, abs=1e-9), pytest.approx(0.0, abs=1e-9))
    assert back[0] < _exact(problem) - 0.05 and back[1] > _exact(problem) + 0.05
