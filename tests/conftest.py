"""Shared fixtures: tiny scenarios built in Python, and the paths of the shipped scenarios.

Every scenario here is in the sagittal plane, in a 2 x 1 m box whose floor is y = 0,
with the format's defaults (mass 0.1 kg, friction 0.1, 2 fingers, 7 slices).
"""

from __future__ import annotations

import dataclasses
import math
import signal
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.paths import SCENARIOS as SCENARIO_DIR
from tests.scenes import BOX, rectangle, square_scenario
from vimiqp.scenario import ObjectShape, Pose, Scenario


@pytest.fixture
def square_on_floor() -> Scenario:
    """A 0.2 m square (0.1 kg) resting on the floor at x = 0; start = goal, at rest."""
    return dataclasses.replace(square_scenario(), name="square-on-floor",
                               description="A square at rest on the floor.")


@pytest.fixture
def rectangle_in_box() -> Scenario:
    """A 0.1 x 0.3 rectangle standing on the floor at x = -0.4, to be laid down at x = 0.4."""
    return Scenario(name="rectangle-in-box", plane="sagittal",
                    object=ObjectShape(rectangle(0.1, 0.3), mass=0.1), environment=BOX,
                    start=Pose(-0.4, 0.15, 0.0), goal=Pose(0.4, 0.05, -math.pi / 2),
                    description="Move a standing rectangle across an empty box and lay it down.")


@pytest.fixture
def scenario_paths() -> list[Path]:
    """Every shipped scenario file, scenarios/*.yaml, sorted."""
    paths = sorted(SCENARIO_DIR.glob("*.yaml"))
    assert paths, f"no scenario files in {SCENARIO_DIR}"
    return paths


@pytest.fixture
def python_sigint() -> Iterator[None]:
    """Python's own SIGINT handler (KeyboardInterrupt), whatever the test run inherited: a
    shell without job control starts background jobs (``make test &``, ``nohup``) with
    SIGINT ignored, and a process the test spawns inherits that. Tests of Ctrl-C passed
    there only while an earlier command run in the same process had left its own handler
    behind (it no longer does: cli/common.py); a fresh clone's run failed three (session
    20)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)
