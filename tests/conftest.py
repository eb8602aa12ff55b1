"""Shared fixtures: tiny scenarios built in Python, and the paths of the shipped scenarios.

Every scenario here is in the sagittal plane, in a 2 x 1 m box whose floor is y = 0,
with the format's defaults (mass 0.1 kg, friction 0.1, 2 fingers, 7 slices).
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from vimiqp.scenario import Environment, ObjectShape, Pose, Scenario

ROOT = Path(__file__).resolve().parent.parent
SCENARIO_DIR = ROOT / "scenarios"
BOX = Environment(boundary=((-1.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-1.0, 1.0)))


def _rectangle(width: float, height: float) -> tuple[tuple[float, float], ...]:
    """A width x height rectangle centred on the body origin, counter-clockwise."""
    w, h = width / 2, height / 2
    return ((-w, -h), (w, -h), (w, h), (-w, h))


@pytest.fixture
def square_on_floor() -> Scenario:
    """A 0.2 m square (0.1 kg) resting on the floor at x = 0; start = goal, at rest."""
    rest = Pose(0.0, 0.1, 0.0)
    return Scenario(name="square-on-floor", plane="sagittal",
                    object=ObjectShape(_rectangle(0.2, 0.2), mass=0.1), environment=BOX,
                    start=rest, goal=rest, description="A square at rest on the floor.")


@pytest.fixture
def rectangle_in_box() -> Scenario:
    """A 0.1 x 0.3 rectangle standing on the floor at x = -0.4, to be laid down at x = 0.4."""
    return Scenario(name="rectangle-in-box", plane="sagittal",
                    object=ObjectShape(_rectangle(0.1, 0.3), mass=0.1), environment=BOX,
                    start=Pose(-0.4, 0.15, 0.0), goal=Pose(0.4, 0.05, -math.pi / 2),
                    description="Move a standing rectangle across an empty box and lay it down.")


@pytest.fixture
def scenario_paths() -> list[Path]:
    """Every shipped scenario file, scenarios/*.yaml, sorted."""
    paths = sorted(SCENARIO_DIR.glob("*.yaml"))
    assert paths, f"no scenario files in {SCENARIO_DIR}"
    return paths
