"""The quasi-static screen in the search (issue #17): it is a relaxation of the contact
level, so it passes every knot of every contact window the contact level accepts, on
real plans (with and without finger workspaces); and a motion that fails only for its
inertial load is retried slower along the same path."""

from __future__ import annotations

import numpy as np
import pytest

import vimiqp.search.forward as forward
from tests.paths import SCENARIOS
from vimiqp.contact.screen import screen_motion
from vimiqp.scenario.reader import load_scenario
from vimiqp.search.trajectory import Trajectory


@pytest.mark.slow
@pytest.mark.parametrize("name", ["unpeg-traversal", "unpeg", "yumi/unpeg-traversal"])
def test_every_accepted_window_passes_the_screen(monkeypatch, name: str) -> None:
    """Planned with the screen off, every window the contact level keeps (also those
    later backtracked) is screened knot by knot, on the contact level's own poses."""
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    options = scenario.planner.with_overrides(screen_knots=False, time_limit=120.0)
    kept: list[tuple[np.ndarray, int]] = []
    store = Trajectory.store

    def recording(self, problem, solution, offset) -> None:  # type: ignore[no-untyped-def]
        kept.append((problem.poses.copy(), problem.first_step))
        store(self, problem, solution, offset)

    monkeypatch.setattr(Trajectory, "store", recording)
    plan = forward.plan(scenario, options)
    assert plan.status == "solved" and kept
    for poses, first in kept:
        verdict = screen_motion(scenario, poses, first, options)
        assert verdict.passed, (first, verdict)
        assert verdict.knots >= 1


@pytest.mark.slow
def test_the_screen_leaves_a_plan_that_never_fails_it_unchanged() -> None:
    """The traversal unpeg's motions all pass the screen: the same plan on and off."""
    scenario = load_scenario(SCENARIOS / "unpeg-traversal.yaml")
    on = forward.plan(scenario, scenario.planner)
    off = forward.plan(scenario, scenario.planner.with_overrides(screen_knots=False))
    assert on.stats.screen is not None and on.stats.screen.motions_screened_out == 0
    assert on.stats.screen.knots_screened > 0
    assert [s.pose for s in on.steps] == [s.pose for s in off.steps]
    assert off.stats.screen is not None and off.stats.screen.knots_screened == 0
