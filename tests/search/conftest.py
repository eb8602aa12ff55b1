"""Shared set-up of the search tests that replace the contact level by stubs: the
square of tests/scenes.py at rest on the floor, its roadmap, and a search from its rest."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import vimiqp.search.forward as forward
from tests.scenes import square_scenario
from vimiqp.geometry.collision import free_space
from vimiqp.roadmap import Roadmap, RoadmapValues, build_roadmap, value_iteration

SQUARE_REST = (0.0, 0.1, 0.0)  # the square's start pose (x, y in m, theta in rad)


@pytest.fixture(scope="module")
def roadmap() -> Roadmap:
    """The square's roadmap (the search options the tests change do not change it)."""
    scenario = square_scenario()
    return build_roadmap(scenario, scenario.planner)


def square_search(roadmap: Roadmap, values: RoadmapValues | None = None,
                  **options: Any) -> forward.Search:
    """A search of the square's scenario with ``options`` over its defaults, on
    ``roadmap`` (valued by value iteration unless ``values``), seed 0, no deadline, its
    trajectory at the square's rest."""
    scenario = square_scenario()
    search = forward.Search(scenario, scenario.planner.with_overrides(**options), roadmap,
                            value_iteration(roadmap) if values is None else values,
                            np.random.default_rng(0), math.inf, None,
                            free=free_space(scenario.environment))
    search.trajectory.extend(np.array([SQUARE_REST]))
    return search
