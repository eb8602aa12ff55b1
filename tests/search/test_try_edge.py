"""How the forward pass tries an edge (vimiqp.search.forward._try_edge): the motions of
EdgeTries in attempt order, the odd try of each pair after a rest of ``dwell_steps``
knots at the current pose (so the fingers can regrasp), a failed try leaving the
trajectory as it was. The contact level is replaced by a recorder that rejects every
motion, so every try is seen."""

from __future__ import annotations

import math

import numpy as np
import pytest

import vimiqp.search.forward as forward
from tests.scenes import square_scenario
from vimiqp.geometry.collision import free_space
from vimiqp.motion.proposals import EdgeTries
from vimiqp.roadmap import Roadmap, build_roadmap, value_iteration


@pytest.fixture(scope="module")
def roadmap() -> Roadmap:
    """The square's roadmap (dwell_steps and max_samples do not change it)."""
    scenario = square_scenario()
    return build_roadmap(scenario, scenario.planner)


@pytest.mark.parametrize("dwell", [3, 1])
def test_odd_tries_rest_first_and_rejected_tries_leave_no_trace(monkeypatch, roadmap, dwell
                                                                ) -> None:
    scenario = square_scenario()
    options = scenario.planner.with_overrides(max_samples=6, dwell_steps=dwell)
    search = forward._Search(scenario, options, roadmap, value_iteration(roadmap),
                             np.random.default_rng(0), math.inf, None,
                             free=free_space(scenario.environment))
    start = (0.0, 0.1, 0.0)
    search.trajectory.extend(np.array([start]))
    i = roadmap.start_region
    j = next(n for n in roadmap.neighbours[i]
             if roadmap.regions[n].slice_index != roadmap.regions[i].slice_index)
    seen: list[np.ndarray] = []

    def reject(search_: forward._Search, length: int, goal: bool) -> bool:
        seen.append(search_.trajectory.array()[length:].copy())
        return False

    monkeypatch.setattr(forward, "_check_contacts", reject)
    assert not forward._try_edge(search, i, j, goal=False)
    assert len(search.trajectory) == 1 and search.samples_tried == 6

    # the same motions, from a generator in the same state
    tries = EdgeTries(forward.Edge(scenario, options, search.free, roadmap.regions[i],
                                   roadmap.regions[j], False), start, np.random.default_rng(0))
    expected = [(attempt, tries.motion(attempt)) for attempt in range(6)]
    made = [(attempt, m) for attempt, m in expected if m is not None]
    assert len(seen) == len(made) == 6 - search.failures["collision"]
    assert {attempt % 2 for attempt, _ in made} == {0, 1}  # both kinds of try were made
    for new, (attempt, motion) in zip(seen, made, strict=True):
        rest = dwell if attempt % 2 else 0
        assert np.allclose(new[:rest], start) and len(new) == rest + len(motion.poses)
        assert np.allclose(new[rest:], motion.poses)
        assert not np.allclose(new[rest], start)  # the motion itself starts moving
