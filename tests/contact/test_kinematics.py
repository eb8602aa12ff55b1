"""Object kinematics of the contact level (plan-format rule 5), against hand-computed values.

Second derivatives are backward differences with the object at rest before step 0:
a[t] = (v[t] - 2 v[t-1] + v[t-2]) / dt^2 with v[-1] = v[-2] = v[0].
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.scenes import BOX, SQUARE
from vimiqp.contact import build_problem
from vimiqp.contact.kinematics import (
    backward_second_difference,
    backward_velocity,
    body_points_world,
    com_positions,
    object_kinematics,
)
from vimiqp.options import PlannerOptions
from vimiqp.scenario import ObjectShape, Pose, Scenario

DT = 0.1


def test_second_difference_starts_from_rest() -> None:
    # x = 0, 1, 3, 6 cm: padded 0, 0, 0, 1, 3, 6 -> 0, 1, 1, 1 m/s^2 (dt = 0.1 s).
    x = np.array([0.0, 0.01, 0.03, 0.06])
    assert backward_second_difference(x, DT) == pytest.approx([0.0, 1.0, 1.0, 1.0], abs=1e-12)


def test_second_difference_of_a_turn_and_back() -> None:
    # theta = 0, 0.02, 0.02, 0: kick of +2 rad/s^2, then -2 to stop, then -2 to come back.
    theta = np.array([0.0, 0.02, 0.02, 0.0])
    assert backward_second_difference(theta, DT) == pytest.approx([0.0, 2.0, -2.0, -2.0],
                                                                  abs=1e-12)


def test_constant_velocity_needs_one_kick_only() -> None:
    # From rest to 0.1 m/s in one step (a = 1 m/s^2 at step 1), then no acceleration.
    y = 0.01 * np.arange(6)
    acc = backward_second_difference(y, DT)
    assert acc[1] == pytest.approx(1.0)
    assert acc[2:] == pytest.approx(np.zeros(4), abs=1e-12)


def test_second_difference_of_points_is_per_axis() -> None:
    pts = np.array([[0.0, 0.0], [0.01, -0.02], [0.02, -0.04]])
    acc = backward_second_difference(pts, DT)
    assert acc.shape == (3, 2)
    assert acc[1] == pytest.approx([1.0, -2.0])
    assert acc[2] == pytest.approx([0.0, 0.0], abs=1e-12)


def test_backward_velocity_is_zero_at_the_first_step() -> None:
    v = backward_velocity(np.array([[0.0, 0.0], [0.01, 0.0], [0.03, 0.01]]), DT)
    assert v == pytest.approx(np.array([[0.0, 0.0], [0.1, 0.0], [0.2, 0.1]]))


def test_com_and_body_points_follow_the_rotation() -> None:
    # A quarter turn CCW maps the body x axis onto the world y axis.
    pose = np.array([[1.0, 2.0, math.pi / 2]])
    assert com_positions(pose, (0.1, 0.0))[0] == pytest.approx([1.0, 2.1])
    body = np.array([[0.1, 0.0], [0.0, 0.2]])
    assert body_points_world(body, pose)[0] == pytest.approx(np.array([[1.0, 2.1], [0.8, 2.0]]))


def test_com_acceleration_of_a_rotation_about_an_offset_origin() -> None:
    # com 0.1 m from the origin, turned by 0, 0.1 rad: it moves on a circle of radius 0.1.
    poses = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.1]])
    kin = object_kinematics(poses, (0.1, 0.0), DT)
    moved = np.array([0.1 * math.cos(0.1) - 0.1, 0.1 * math.sin(0.1)])
    assert kin.acceleration[1] == pytest.approx(moved / DT**2)
    assert kin.angular_acceleration == pytest.approx([0.0, 0.1 / DT**2])


@pytest.mark.parametrize(("width", "height", "mass"), [(0.2, 0.2, 0.1), (0.2, 0.6, 0.1),
                                                       (0.1, 0.3, 2.5)])
def test_rectangle_inertia(width: float, height: float, mass: float) -> None:
    # Uniform rectangle about its centre: m (a^2 + b^2) / 12, wherever the body origin is.
    shifted = ((0.3, -0.2), (0.3 + width, -0.2), (0.3 + width, -0.2 + height),
               (0.3, -0.2 + height))
    expected = mass * (width**2 + height**2) / 12
    assert ObjectShape(shifted, mass=mass).inertia == pytest.approx(expected, rel=1e-12)


def test_problem_carries_the_same_kinematics() -> None:
    """build_problem uses these kinematics: a lift of 1 cm, 3 cm, 6 cm gives 1 m/s^2."""
    rest = Pose(0.0, 0.4, 0.0)
    scenario = Scenario(name="lift", plane="sagittal", object=ObjectShape(SQUARE, mass=0.1),
                        environment=BOX, start=rest, goal=rest)
    poses = np.array([[0.0, 0.4 + dy, 0.0] for dy in (0.0, 0.01, 0.03, 0.06)])
    problem = build_problem(scenario, poses, PlannerOptions())
    assert problem.acceleration[:, 1] == pytest.approx([0.0, 1.0, 1.0, 1.0])
    assert problem.acceleration[:, 0] == pytest.approx(np.zeros(4), abs=1e-12)
    assert problem.inertia == pytest.approx(0.1 * 0.08 / 12)
    assert problem.gravity == pytest.approx([0.0, -9.81])
