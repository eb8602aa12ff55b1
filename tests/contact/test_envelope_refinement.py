"""The envelope cut at given contact points (``CtoProblem.envelope_breaks``) and the
feasibility call's refinement that adds them (contact/optimise.py, ``_refined``).

A McCormick piece is exact at its edges (w = s g there), so a cut at a contact point
leaves the MILP no torque there that the point cannot give. Scenes: the 0.2 m square
of tests/scenes.py, lifted in the air by two fingers.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from tests.contact.envelope_range import envelope_w_range, lifted_square
from vimiqp.contact import solve_cto
from vimiqp.contact.decode import step_residuals
from vimiqp.contact.optimise import REFINED_STEPS, refinement_breaks
from vimiqp.contact.problem import CtoProblem
from vimiqp.options import PlannerOptions

CUT = 0.483  # a contact point inside a piece of the 12 equal ones (0.4333-0.5083)


def _problem(breaks: tuple[float, ...] = ()) -> CtoProblem:
    return lifted_square(PlannerOptions(), breaks)


def test_edges_are_the_equal_pieces_cut_at_the_breaks() -> None:
    plain = _problem()
    lo, hi = plain.options.facet_margin, 1.0 - plain.options.facet_margin
    equal = np.linspace(lo, hi, plain.options.mccormick_segments + 1).tolist()
    assert list(plain.envelope_edges) == equal  # bit for bit: the model is unchanged
    # outside the margins, next to an edge, or twice: no new piece
    cut = _problem((CUT, 0.0, 1.0, equal[3] + 1e-9, CUT))
    assert list(cut.envelope_edges) == sorted([*equal, CUT])


def _moment_range(breaks: tuple[float, ...]) -> float:
    """The spread of the envelope's w over its pieces with finger 0 on facet 0 at s = CUT
    and its normal force at 5 N (N m); the exact s g lies within it."""
    problem = _problem(breaks)
    low, high = envelope_w_range(problem, CUT, 5.0)
    assert low <= CUT * 5.0 * float(problem.facet_length[0]) + 1e-9 <= high + 2e-9
    return high - low


@pytest.mark.slow
def test_the_envelope_is_exact_at_a_cut() -> None:
    assert _moment_range(()) > 1e-3  # inside a piece the envelope allows a spread of w
    assert _moment_range((CUT,)) < 1e-9  # at an edge it allows only s g


@pytest.mark.slow
def test_the_breaks_are_the_contact_points_of_the_steps_off_balance() -> None:
    problem = _problem()
    result = solve_cto(problem, 60.0)
    assert result.status == "feasible" and result.solution is not None
    exact = result.solution
    assert refinement_breaks(problem, exact) == ()  # balanced everywhere: nothing to cut
    i = 2  # one touching finger moved 1 cm along its facet at one step: a torque there
    c = next(c for c in range(problem.fingers) if exact.facets[c, i] >= 0)
    positions = exact.positions.copy()
    positions[c, i] += 0.01 * problem.facet_tangent[problem.steps[i], exact.facets[c, i]]
    off = replace(exact, positions=positions)
    torques = step_residuals(problem, off)[1]
    assert torques[i] > 1e-3 and np.delete(torques, i).max() < 1e-6
    touching = sorted({float(exact.s[c, i]) for c in range(problem.fingers)
                       if exact.facets[c, i] >= 0})
    assert touching and len(touching) <= problem.fingers
    assert refinement_breaks(problem, off) == tuple(touching)
    assert REFINED_STEPS >= 1
