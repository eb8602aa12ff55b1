"""``plan_contacts`` (``vimiqp contacts``) verdicts (issue #20): a leg whose contact
optimisation was proven infeasible is ``infeasible``, with the leg named; a leg rejected
otherwise (a spent work budget, an inexact solution) is ``exhausted``."""

from __future__ import annotations

import numpy as np
import pytest

import vimiqp.search.windows as windows
from vimiqp.contact import CtoResult
from vimiqp.scenario import Environment, Fingers, ObjectShape, Pose, Scenario
from vimiqp.search.forward import plan_contacts

SQUARE = ((-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1))
BOX = Environment(((-1.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-1.0, 1.0)))


def _square(mass: float) -> Scenario:
    rest = Pose(0.0, 0.1, 0.0)
    return Scenario(name="square", plane="sagittal", object=ObjectShape(SQUARE, mass),
                    environment=BOX, start=rest, goal=Pose(0.0, 0.16, 0.0),
                    fingers=Fingers(count=2, max_force=10.0))


def _lift() -> list[np.ndarray]:
    """Off the floor by 0.015 m a step: in the air from the first new step on."""
    return [np.array([[0.0, 0.1 + 0.015 * k, 0.0] for k in range(1, 5)])]


def test_lifting_ten_kg_with_two_10_N_fingers_is_infeasible_at_leg_0() -> None:
    result = plan_contacts(_square(10.0), _lift(), final_cost=False)
    assert result.status == "infeasible", result.message
    assert result.message.startswith("leg 0 (steps 1..)") and "proved" in result.message


def test_a_spent_work_budget_is_exhausted(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(windows, "solve_cto", lambda *a, **k: CtoResult("work_limit", None))
    result = plan_contacts(_square(0.1), _lift(), final_cost=False)
    assert result.status == "exhausted", result.message
    assert result.message.startswith("leg 0 ") and "work_limit" in result.message


def test_a_light_square_is_lifted() -> None:
    assert plan_contacts(_square(0.1), _lift(), final_cost=False).status == "solved"
