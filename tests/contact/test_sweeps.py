"""Idle fingers' straight moves kept out of a turning object (issue #13, paper CT4 between
knots): the model constrains each move at ``sweep_samples`` inner points, and between
them the path may dip into the object by at most SWEEP_DEPTH. These tests check that bound
on the half-plane functions themselves, and that a solved model keeps it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.scenes import square_scenario
from vimiqp.contact import build_problem, solve_cto
from vimiqp.contact.model_free_space import SWEEP_DEPTH, sweep_samples
from vimiqp.geometry.polygons import rotation
from vimiqp.options import PlannerOptions


def _spin(steps: int, turn: float) -> np.ndarray:
    """The square in the air at (0, 0.5), turned ``turn`` rad per step about its centre."""
    return np.array([[0.0, 0.5, k * turn] for k in range(steps)])


def _halfplane(P, j: int, pose: np.ndarray) -> tuple[np.ndarray, float]:  # type: ignore[no-untyped-def]
    """Row a, rhs b of object piece j (a single-row piece of the square) at ``pose``."""
    hp = P.object_pieces[j]
    a = hp.A[0] @ rotation(pose[2]).T
    return a, float(hp.b[0] + a @ pose[:2])


def _path_values(P, j: int, t: int, p0: np.ndarray, p1: np.ndarray, s: np.ndarray  # type: ignore[no-untyped-def]
                 ) -> np.ndarray:
    """a(s) . p(s) - b(s) along the move (> 0: inside the object on piece j's side)."""
    out = []
    for x in s:
        a, b = _halfplane(P, j, (1 - x) * P.poses[t] + x * P.poses[t + 1])
        out.append(float(a @ ((1 - x) * p0 + x * p1)) - b)
    return np.array(out)


@pytest.mark.slow
@pytest.mark.parametrize("turn", [0.05, math.radians(20)])
def test_between_samples_a_path_dips_no_more_than_the_bound(turn: float) -> None:
    """For any move inside the finger box, the worst value on a fine grid exceeds the
    worst at the model's sample points by at most SWEEP_DEPTH."""
    P = build_problem(square_scenario(), _spin(3, turn), PlannerOptions())
    n = sweep_samples(P, 0, 1)
    assert n >= 2
    rng = np.random.default_rng(0)
    xmin, ymin, xmax, ymax = P.bounds
    samples, fine = np.arange(n + 1) / n, np.linspace(0.0, 1.0, 2001)
    worst = 0.0
    for _ in range(300):
        p0 = rng.uniform((xmin, ymin), (xmax, ymax))
        p1 = rng.uniform((xmin, ymin), (xmax, ymax))
        for j in range(len(P.object_pieces)):
            gap = _path_values(P, j, 0, p0, p1, fine).max() \
                - _path_values(P, j, 0, p0, p1, samples).max()
            worst = max(worst, gap)
    assert worst <= SWEEP_DEPTH


def test_no_samples_when_the_object_does_not_turn() -> None:
    P = build_problem(square_scenario(), np.array([[0.0, 0.5, 0.0], [0.05, 0.5, 0.0]]),
                      PlannerOptions())
    assert sweep_samples(P, 0, 1) == 0


@pytest.mark.slow
def test_a_solved_spin_keeps_idle_fingers_out_of_the_square() -> None:
    """A square spun 0.15 rad per step while the fingers hold it: every move idle at both
    ends stays outside the square along its straight path (checked on 200 points)."""
    scenario = square_scenario()
    poses = _spin(6, 0.15)
    P = build_problem(scenario, poses, PlannerOptions())
    result = solve_cto(P, 60.0)
    assert result.status == "feasible" and result.solution is not None
    sol = result.solution
    for c in range(P.fingers):
        for t in range(len(poses) - 1):
            if sol.facets[c, t] >= 0 or sol.facets[c, t + 1] >= 0:
                continue  # moves in the object's frame (plan-format rule 3)
            for x in np.linspace(0.0, 1.0, 201):
                pose = (1 - x) * poses[t] + x * poses[t + 1]
                p = (1 - x) * sol.positions[c, t] + x * sol.positions[c, t + 1]
                body = rotation(pose[2]).T @ (p - pose[:2])
                depth = min(0.1 - abs(body[0]), 0.1 - abs(body[1]))  # > 0: inside
                assert depth <= SWEEP_DEPTH + 1e-9, (c, t, x)
