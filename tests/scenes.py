"""The 0.2 m square of the contact-level tests, and its hand-made trajectories.

Shared by tests/test_contact.py, test_grasps.py, test_solver.py and
benchmarks/cto_bench.py (which reproduces the final-cost table of docs/performance.md).
Poses are (x, y, theta) in metres and radians, world frame, ``dt`` apart.
"""

from __future__ import annotations

import math

import numpy as np

from vimiqp.scenario import Environment, Fingers, ObjectShape, Plane, Pose, Scenario

SQUARE = ((-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1))  # facets 0 bottom .. 3 left
BOX = Environment(boundary=((-1.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-1.0, 1.0)))


def square_scenario(environment: Environment = BOX, mass: float = 0.1,
                    plane: Plane = "sagittal") -> Scenario:
    """The square (``mass`` kg) at rest on the floor at x = 0, 2 fingers of at most 10 N."""
    rest = Pose(0.0, 0.1, 0.0)
    return Scenario(name="square", plane=plane, object=ObjectShape(SQUARE, mass=mass),
                    environment=environment, start=rest, goal=rest,
                    fingers=Fingers(count=2, max_force=10.0))


def lift(steps: int, y0: float = 0.4, dy: float = 0.015) -> np.ndarray:
    """The square raised ``dy`` per step from y = ``y0``, in the air throughout."""
    return np.array([[0.0, y0 + dy * k, 0.0] for k in range(steps)])


def pivot(steps: int = 8, degrees: float = 30.0) -> np.ndarray:
    """The square turned CCW about its bottom-left corner (-0.1, 0) from 0 to ``degrees``."""
    out = []
    for k in range(steps):
        th = math.radians(degrees) * k / (steps - 1)
        c, s = math.cos(th), math.sin(th)
        out.append([-0.1 + 0.1 * c - 0.1 * s, 0.1 * s + 0.1 * c, th])
    return np.array(out)
