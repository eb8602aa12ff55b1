"""The robot's finger limits in the contact optimisation (issue #15), on hand-made
trajectories of the 0.2 m square (0.1 kg, friction 0.1, 2 fingers of at most 10 N,
dt = 0.1 s): cases that only the limits decide, and each limit checked on the decoded
positions (world frame, metres)."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
from shapely.geometry import Point, Polygon

from tests.scenes import lift, square_scenario
from vimiqp.contact import FingerBoundary, build_problem, solve_cto
from vimiqp.contact.decode import ContactSolution
from vimiqp.finger_limits import FingerLimits, FingerOrder
from vimiqp.options import PlannerOptions
from vimiqp.scenario import Fingers

TIME_LIMIT = 60.0
FAR = np.array([[-0.95, 0.95], [0.95, 0.95]])  # two idle fingers, about 1 m from the square


def _solve(limits: FingerLimits, poses: np.ndarray, first_step: int = 0,
           boundary: FingerBoundary | None = None) -> tuple[str, ContactSolution | None]:
    scenario = dataclasses.replace(square_scenario(), fingers=Fingers(2, 10.0, limits))
    problem = build_problem(scenario, poses, PlannerOptions(), first_step=first_step,
                            boundary=boundary)
    result = solve_cto(problem, TIME_LIMIT)
    return result.status, result.solution


def _far_boundary() -> FingerBoundary:
    return FingerBoundary(positions=FAR, positions_before=FAR, facet=(None, None), s=(0.5, 0.5))


def _spin(steps: int = 10, degrees: float = 20.0) -> np.ndarray:
    """The square turned CCW about its centre at (0, 0.5), in the air."""
    return np.array([[0.0, 0.5, math.radians(degrees) * k / (steps - 1)] for k in range(steps)])


@pytest.mark.slow
@pytest.mark.parametrize(("speed", "status"), [(None, "feasible"), (1.0, "infeasible"),
                                               (20.0, "feasible")])
def test_a_one_metre_finger_jump_needs_the_speed(speed: float | None, status: str) -> None:
    """The square is in the air from the window's first step: a finger must touch it at
    once, from about 1 m away. At 1 m/s a finger moves 0.1 m per step: infeasible."""
    got, solution = _solve(FingerLimits(max_speed=speed), lift(12), 2, _far_boundary())
    assert got == status
    if solution is not None:
        path = np.concatenate([FAR[:, None, :], solution.positions], axis=1)
        jumps = np.linalg.norm(np.diff(path, axis=1), axis=2)
        assert jumps.max() > 0.9  # the jump is made
        assert jumps.max() <= (speed or math.inf) * 0.1 + 1e-9


def test_every_move_keeps_the_speed_and_the_workspace() -> None:
    """A lift with 1.5 m/s fingers, each in its own half of the box (they overlap by 0.1 m
    about x = 0): every move within 0.15 m, every knot in its workspace."""
    left = ((-1.0, 0.0), (0.05, 0.0), (0.05, 1.0), (-1.0, 1.0))
    right = ((-0.05, 0.0), (1.0, 0.0), (1.0, 1.0), (-0.05, 1.0))
    status, solution = _solve(FingerLimits(workspaces=(left, right), max_speed=1.5), lift(10))
    assert status == "feasible" and solution is not None
    assert np.linalg.norm(np.diff(solution.positions, axis=1), axis=2).max() <= 0.15 + 1e-9
    for c, polygon in enumerate((left, right)):
        for p in solution.positions[c]:
            assert Polygon(polygon).buffer(1e-7).contains(Point(p))


def test_order_keeps_the_fingers_on_their_sides() -> None:
    """Turning the square in the air takes a couple. Without the order the solver puts
    finger 0 below and finger 1 above, finger 0 up to 6 cm to the right; with order along
    x (slack 0) finger 0 never is right of finger 1, and the turn is still made."""
    _, free = _solve(FingerLimits(), _spin())
    assert free is not None
    assert (free.positions[0, :, 0] - free.positions[1, :, 0]).max() > 0.05
    status, ordered = _solve(FingerLimits(order=FingerOrder((1.0, 0.0), 0.0)), _spin())
    assert status == "feasible" and ordered is not None
    assert (ordered.positions[0, :, 0] - ordered.positions[1, :, 0]).max() <= 1e-9


@pytest.mark.slow
def test_separation_holds_at_every_step() -> None:
    """Without limits the couple's fingers are 0.2 m apart (one above, one below); with
    separation [0.21, 0.6] they stay further apart, and the turn is still made."""
    _, free = _solve(FingerLimits(), _spin(6, 12.0))
    assert free is not None
    assert np.linalg.norm(free.positions[0] - free.positions[1], axis=1).min() < 0.21
    status, solution = _solve(FingerLimits(separation=(0.21, 0.6)), _spin(6, 12.0))
    assert status == "feasible" and solution is not None
    for i, j in itertools.combinations(range(2), 2):
        gaps = np.linalg.norm(solution.positions[i] - solution.positions[j], axis=1)
        assert gaps.min() >= 0.21 - 1e-9 and gaps.max() <= 0.6 + 1e-9
