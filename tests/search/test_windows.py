"""How one sampled motion reaches the contact level (vimiqp.search.windows): chunks of
``chunk_steps`` after a window of ``window`` prefix steps, a wider window on a failed
chunk, and (``whole_motion_retry``) the whole motion in one call when a later chunk
fails. The calls are recorded by a stub that answers from a table; a real lay-down
shows what the whole-motion call buys."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

import vimiqp.search.windows as windows
from tests.scenes import rectangle
from vimiqp.geometry.collision import free_space
from vimiqp.motion.sampling import pivot_motion
from vimiqp.options import PlannerOptions
from vimiqp.scenario import Environment, Fingers, ObjectShape, Pose, Scenario
from vimiqp.search import plan_contacts
from vimiqp.search.trajectory import Trajectory
from vimiqp.verify import verify_plan

PREFIX, MOTION = 20, 14  # accepted steps before the motion, its new knots


def _calls(monkeypatch, answers: dict[tuple[int, int], bool], **options: object
           ) -> tuple[bool, list[tuple[int, int]]]:
    """check_contacts on a motion of MOTION knots after PREFIX steps; the (first, stop)
    ranges it solves, each answered from ``answers`` (absent: feasible)."""
    seen: list[tuple[int, int]] = []

    def solve(search, first: int, stop: int, cost: bool) -> bool:
        seen.append((first, stop))
        return answers.get((first, stop), True)

    monkeypatch.setattr(windows, "_solve_range", solve)
    options = {"whole_motion_retry": True, **options}
    search = SimpleNamespace(options=PlannerOptions(**options), trajectory=[0] * (PREFIX + MOTION),
                             scenario=SimpleNamespace(plane="sagittal"))
    return windows.check_contacts(search, PREFIX, goal=False), seen  # type: ignore[arg-type]


def _table_calls(monkeypatch, answers: dict[tuple[int, int], bool], plane: str = "traversal"
                 ) -> tuple[bool, list[tuple[int, int]], Trajectory]:
    """As ``_calls``, on a real trajectory (x = 0.01 m per step) in ``plane``, so that a
    rest on the table can be put in; the options' defaults (no whole-motion call)."""
    seen: list[tuple[int, int]] = []

    def solve(search, first: int, stop: int, cost: bool) -> bool:
        seen.append((first, stop))
        return answers.get((first, stop), True)

    monkeypatch.setattr(windows, "_solve_range", solve)
    trajectory = Trajectory()
    trajectory.extend(np.array([[0.01 * k, 0.2, 0.0] for k in range(PREFIX + MOTION)]))
    search = SimpleNamespace(options=PlannerOptions(), trajectory=trajectory,
                             scenario=SimpleNamespace(plane=plane))
    ok = windows.check_contacts(search, PREFIX, goal=False)  # type: ignore[arg-type]
    return ok, seen, trajectory


def test_a_later_chunk_on_the_table_rests_before_the_wide_window(monkeypatch) -> None:
    """The second chunk (26..31) fails: dwell_steps (3) copies of step 25's pose go in
    before it and the chunk is solved with them (26..34), then the motion goes on."""
    ok, seen, trajectory = _table_calls(monkeypatch, {(26, 32): False})
    assert ok and seen == [(18, 26), (26, 32), (26, 35), (35, 37)]
    poses = trajectory.array()
    assert len(poses) == PREFIX + MOTION + 3
    assert np.array_equal(poses[26:29], np.repeat(poses[25:26], 3, axis=0))
    assert poses[29, 0] == pytest.approx(0.26) and poses[-1, 0] == pytest.approx(0.33)


def test_a_failed_rest_is_taken_out_and_the_wide_window_follows(monkeypatch) -> None:
    ok, seen, trajectory = _table_calls(monkeypatch, {(26, 32): False, (26, 35): False})
    assert ok and seen == [(18, 26), (26, 32), (26, 35), (18, 32), (32, 34)]
    assert np.allclose(trajectory.array()[:, 0], 0.01 * np.arange(PREFIX + MOTION))


def test_no_rest_in_the_sagittal_plane(monkeypatch) -> None:
    """There the fingers carry the weight of an object in the air: a rest is no regrasp."""
    ok, seen, _ = _table_calls(monkeypatch, {(26, 32): False}, plane="sagittal")
    assert ok and seen == [(18, 26), (26, 32), (18, 32), (32, 34)]


def test_chunks_after_a_window_of_the_prefix(monkeypatch) -> None:
    ok, seen = _calls(monkeypatch, {})
    assert ok and seen == [(18, 26), (26, 32), (32, 34)]


def test_a_failed_later_chunk_is_retried_wide_then_the_whole_motion_once(monkeypatch) -> None:
    second, wide = (26, 32), (18, 32)  # wide: wide_window (8) steps before the chunk
    ok, seen = _calls(monkeypatch, {second: False, wide: False})
    assert ok and seen == [(18, 26), second, wide, (12, 34)]  # from 8 steps before the motion
    ok, seen = _calls(monkeypatch, {second: False, wide: False, (12, 34): False})
    assert not ok and seen[-1] == (12, 34)


@pytest.mark.parametrize("answers", [{(18, 26): False, (12, 26): False}, {}])
def test_no_whole_motion_call_after_a_first_chunk_or_with_the_option_off(monkeypatch, answers
                                                                        ) -> None:
    """A failed first chunk already had the whole motion's start and the wide window;
    with the option off a later chunk's failure rejects the motion."""
    failing = answers or {(26, 32): False, (18, 32): False}
    ok, seen = _calls(monkeypatch, failing, whole_motion_retry=bool(answers))
    assert not ok and (12, 34) not in seen


@pytest.mark.slow
def test_a_thin_block_laid_down_about_its_corner_needs_the_whole_motion() -> None:
    """A 0.159 x 0.566 m block (pivot-corner-03's) leaning at -60 degrees on its corner is
    laid down about it, flat on the floor, in 14 knots: three chunks. Chunked, the first
    two choose a grasp from which the last steps cannot brake the fall (infeasible);
    solved whole, the fingers squeeze the block along its length from the start and the
    plan is found (exact: the contact level's polish and verify's rules)."""
    room = Environment(boundary=((-0.671, 0.0), (0.842, 0.0), (0.842, 0.757), (-0.671, 0.757)))
    block = ObjectShape(rectangle(0.159, 0.566), mass=0.1)
    corner = (0.0855, 0.0)  # the lower-right corner, on the floor
    leaning = (0.0855 + 0.283 * math.sin(math.pi / 3) - 0.0795 * math.cos(math.pi / 3),
               0.283 * math.cos(math.pi / 3) + 0.0795 * math.sin(math.pi / 3), -math.pi / 3)
    scenario = Scenario(name="lay-down", plane="sagittal", object=block, environment=room,
                        start=Pose(*leaning), goal=Pose(0.3685, 0.0795, -math.pi / 2),
                        fingers=Fingers(count=2, max_force=10.0))
    motion = pivot_motion(free_space(room), block, leaning, np.array(corner), -math.pi / 2,
                          scenario.planner)
    assert motion is not None and len(motion.poses) == 14  # chunks of 6, 6 and 2 knots
    leg = motion.poses.copy()
    leg[-1] = scenario.goal.as_tuple()
    chunked = plan_contacts(scenario, [leg], scenario.planner, final_cost=False)  # the default
    whole = plan_contacts(scenario, [leg], scenario.planner.with_overrides(
        whole_motion_retry=True), final_cost=False)
    assert chunked.status == "infeasible"
    assert whole.status == "solved" and verify_plan(whole, scenario).passed
