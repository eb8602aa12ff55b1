"""The 0.2 m square in a 2 x 1 m box: the one definition every test and cto_bench uses.

In Python (``SQUARE``, ``BOX``, ``square_scenario``), as YAML text for the file-level tests
(``SQUARE_TEXT``, ``BOX_TEXT``, ``square_in_box``), and the hand-made trajectories of the
contact-level tests (``lift``, ``pivot``; benchmarks/cto_bench.py reproduces the final-cost
table of docs/performance.md with them). The box's floor is y = 0, x in [-1, 1]; the
square is centred on its body origin, so it rests on the floor at y = 0.1.
Poses are (x, y, theta) in metres and radians, world frame, ``dt`` apart.
Use: ``from tests.scenes import SQUARE`` (the repository root is on sys.path).
"""

from __future__ import annotations

import math

import numpy as np

from vimiqp.scenario import Environment, Fingers, ObjectShape, Plane, Pose, Scenario

SQUARE = ((-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1))  # facets 0 bottom .. 3 left
BOX_OUTLINE = ((-1.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-1.0, 1.0))
BOX = Environment(boundary=BOX_OUTLINE)
SQUARE_TEXT = "[[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]"  # SQUARE in YAML
BOX_TEXT = "[[-1, 0], [1, 0], [1, 1], [-1, 1]]"  # BOX_OUTLINE in YAML


def rectangle(width: float, height: float) -> tuple[tuple[float, float], ...]:
    """A width x height rectangle centred on the body origin, counter-clockwise."""
    w, h = width / 2, height / 2
    return ((-w, -h), (w, -h), (w, h), (-w, h))


def square_scenario(environment: Environment = BOX, mass: float = 0.1,
                    plane: Plane = "sagittal") -> Scenario:
    """The square (``mass`` kg) at rest on the floor at x = 0, 2 fingers of at most 10 N."""
    rest = Pose(0.0, 0.1, 0.0)
    return Scenario(name="square", plane=plane, object=ObjectShape(SQUARE, mass=mass),
                    environment=environment, start=rest, goal=rest,
                    fingers=Fingers(count=2, max_force=10.0))


def square_in_box(name: str, goal: str = "[0, 0.1, 0]") -> str:
    """The YAML text of the scene named ``name``: the square at rest at x = 0 ending at
    ``goal`` (sagittal plane, the format's defaults for everything else)."""
    return (f"name: {name}\n"
            "plane: sagittal\n"
            "object:\n"
            f"  vertices: {SQUARE_TEXT}\n"
            "environment:\n"
            f"  boundary: {BOX_TEXT}\n"
            "start: [0, 0.1, 0]\n"
            f"goal: {goal}\n")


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
