"""The sequential LP of the exact-torque polish (contact/polish.py, ``_sequential_lp``)
gives up once its linearisation error stalls, and only then: each round is one
linearised LP and one exact LP, so the rounds it runs are the LPs it pays for.

The LPs are replaced by a scripted sequence of errors (N m) and exact LPs that never
solve, except where said; the real model is the 0.2 m square lifted by two fingers.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import pytest

import vimiqp.contact.polish as polish
from tests.scenes import lift, square_scenario
from vimiqp.contact import build_model, build_problem
from vimiqp.options import PlannerOptions
from vimiqp.solver import SolverSession

ROUNDS = 6


def _run(monkeypatch: pytest.MonkeyPatch, errors: list[float | None],
         exact_at: int | None = None) -> tuple[bool, int]:
    """(whether the polish became exact, the linearised LPs it solved)."""
    problem = build_problem(square_scenario(), lift(4), PlannerOptions(polish_rounds=ROUNDS))
    h = build_model(problem)
    solved: list[int] = []

    def linearised(*args: Any, **kwargs: Any) -> float | None:
        solved.append(1)
        return errors[len(solved) - 1]

    def exact(*args: Any, **kwargs: Any) -> SimpleNamespace:
        return SimpleNamespace(has_solution=len(solved) == exact_at)

    monkeypatch.setattr(polish, "_linearised_solve", linearised)
    monkeypatch.setattr(polish, "_exact_solve", exact)
    exact_now = polish._sequential_lp(h, problem, SolverSession(h.model), float("inf"))
    return exact_now, len(solved)


def test_an_error_that_stays_the_same_stops_after_the_second_round(
        monkeypatch: pytest.MonkeyPatch) -> None:
    assert _run(monkeypatch, [0.0532] * ROUNDS) == (False, 2)


def test_an_error_that_grows_stops_too(monkeypatch: pytest.MonkeyPatch) -> None:
    assert _run(monkeypatch, [0.0331, 0.0538, 0.0532, 0.0532, 0.0532, 0.0532]) == (False, 2)


def test_a_falling_error_runs_every_round(monkeypatch: pytest.MonkeyPatch) -> None:
    """Seen on the corridor: 0.540, 0.521, 0.511, 0.492, 0.487 ... falls 1-4 % a round."""
    errors = [0.540, 0.521, 0.511, 0.492, 0.487, 0.4869]
    assert _run(monkeypatch, errors) == (False, ROUNDS)


def test_a_zero_error_goes_on_to_the_round_whose_exact_lp_solves(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """Seen on the peg: error 0 from round 1, the exact LP solving only in round 4."""
    assert _run(monkeypatch, [0.0] * ROUNDS, exact_at=4) == (True, 4)


def test_a_falling_error_whose_exact_lp_solves_is_exact(
        monkeypatch: pytest.MonkeyPatch) -> None:
    assert _run(monkeypatch, [0.0838, 0.0264, 0.0264], exact_at=2) == (True, 2)
