"""The envelope's piece encoded in binary (``envelope_encoding`` "log",
contact/model.py ``add_log_envelope``) against one binary per piece ("pieces").

Once its binaries are integral the log form is the same relaxation of w = s g as the
piecewise one (CT2): the McCormick envelope of the piece that holds s. It needs
ceil(log2 K) binaries per finger and step instead of K. Scene: the 0.2 m square of
tests/scenes.py, lifted in the air by two fingers.
"""

from __future__ import annotations

import numpy as np
import pyomo.environ as pyo
import pytest

from tests.contact.envelope_range import envelope_w_range, lifted_square
from vimiqp.contact import build_model, solve_cto
from vimiqp.contact.decode import step_residuals
from vimiqp.contact.problem import CtoProblem
from vimiqp.options import PlannerOptions

INSIDE = 0.483  # a contact point inside the piece 0.4333-0.5083 of the 12 equal ones
FORCE = 5.0  # N, finger 0's normal force on facet 0


def _problem(encoding: str, breaks: tuple[float, ...] = ()) -> CtoProblem:
    return lifted_square(PlannerOptions(envelope_encoding=encoding), breaks)


def _w_range(encoding: str, s: float) -> tuple[float, float]:
    return envelope_w_range(_problem(encoding), s, FORCE)


@pytest.mark.slow
def test_log_envelope_is_the_piecewise_relaxation() -> None:
    length = float(_problem("log").facet_length[0])
    exact = INSIDE * FORCE * length
    pieces, log = _w_range("pieces", INSIDE), _w_range("log", INSIDE)
    assert pieces[0] < exact - 1e-3 and pieces[1] > exact + 1e-3  # a spread inside a piece
    assert np.allclose(log, pieces, atol=1e-9)
    edge = list(_problem("log").envelope_edges)[3]
    low, high = _w_range("log", edge)
    assert high - low < 1e-9 and abs(low - edge * FORCE * length) < 1e-9  # exact at an edge


def _binaries(problem: CtoProblem) -> int:
    return sum(1 for v in build_model(problem).model.component_data_objects(pyo.Var)
               if v.is_binary())


def test_log_envelope_needs_four_binaries_for_twelve_pieces() -> None:
    pieces, log = _problem("pieces"), _problem("log")
    finger_steps = pieces.fingers * len(pieces.steps)
    assert pieces.options.mccormick_segments == 12
    assert _binaries(pieces) - _binaries(log) == finger_steps * (12 - 4)


def test_unequal_pieces_keep_one_binary_per_piece() -> None:
    cut = _problem("log", breaks=(INSIDE,))  # 13 unequal pieces: no binary code for them
    assert _binaries(cut) == _binaries(_problem("pieces", breaks=(INSIDE,)))


@pytest.mark.slow
def test_log_envelope_lifts_the_square_with_exact_torques() -> None:
    problem = _problem("log")
    result = solve_cto(problem, 60.0)
    assert result.status == "feasible" and result.solution is not None
    force, torque = step_residuals(problem, result.solution)
    scale = problem.torque_scale
    assert float(np.max(np.abs(torque))) <= problem.options.torque_tolerance * scale
    assert float(np.max(np.abs(force))) < 1e-6

