"""Tasks that only the robot's finger limits decide (issue #15), proven before any search:
a 0.2 m square of 0.1 kg (weight 0.981 N) in a 2 x 1 m box, fingers of at most 0.6 N, so
that holding it in the air takes both fingers."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from shapely.geometry import Point, Polygon

from vimiqp.contact.holding import holding_at_rest
from vimiqp.finger_limits import FingerLimits
from vimiqp.motion.proposals import regrasp_steps
from vimiqp.scenario import Environment, Fingers, ObjectShape, Pose, Scenario
from vimiqp.scenario.robots import YUMI
from vimiqp.search.forward import plan
from vimiqp.verify import verify_plan

SQUARE = ((-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1))
BOX = ((-1.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-1.0, 1.0))
LEFT = ((-1.0, 0.0), (0.2, 0.0), (0.2, 1.0), (-1.0, 1.0))  # x <= 0.2: the start only
EVERYWHERE = BOX
GOAL_IN_THE_AIR = Pose(0.5, 0.5, 0.0)  # x in [0.4, 0.6]: outside LEFT


def _square(limits: FingerLimits, goal: Pose = GOAL_IN_THE_AIR) -> Scenario:
    scenario = Scenario(name="square", plane="sagittal", object=ObjectShape(SQUARE, 0.1),
                        environment=Environment(BOX), start=Pose(0.0, 0.1, 0.0), goal=goal,
                        fingers=Fingers(count=2, max_force=0.6, limits=limits))
    return dataclasses.replace(scenario,
                               planner=scenario.planner.with_overrides(time_limit=60.0))


def test_a_goal_that_needs_both_fingers_but_one_cannot_reach_is_infeasible() -> None:
    scenario = _square(FingerLimits(workspaces=(EVERYWHERE, LEFT)))
    free = _square(FingerLimits())
    options = scenario.planner
    assert holding_at_rest(free, GOAL_IN_THE_AIR.as_tuple(), options).held  # 1.2 N > 0.981 N
    assert not holding_at_rest(scenario, GOAL_IN_THE_AIR.as_tuple(), options).held
    result = plan(scenario)
    assert result.status == "infeasible" and not result.steps
    assert result.message.startswith("fingers.workspace: the goal pose (0.5 m, 0.5 m, 0 deg)")
    assert "fingers that reach it there (0)" in result.message
    assert result.stats.search is None  # reported before any search


def test_an_object_no_finger_can_reach_is_infeasible_before_the_search() -> None:
    far = ((-1.0, 0.8), (-0.8, 0.8), (-0.8, 1.0), (-1.0, 1.0))
    result = plan(_square(FingerLimits(workspaces=(far, far)), goal=Pose(0.3, 0.1, 0.0)))
    assert result.status == "infeasible" and result.stats.search is None
    assert result.message == "fingers.workspace: no finger can reach the object at the start pose"


def test_regrasp_rests_give_a_finger_time_to_cross_the_object() -> None:
    """The square's radius is 0.1414 m: at 0.5 m/s a finger covers 0.049 m per step
    (0.05 cos(pi/16)), so crossing 2 R takes 6 steps; at 1.5 m/s the 3 dwell steps do."""
    options = _square(FingerLimits()).planner
    assert regrasp_steps(_square(FingerLimits()), options) == options.dwell_steps == 3
    assert regrasp_steps(_square(FingerLimits(max_speed=0.5)), options) == 6
    assert regrasp_steps(_square(FingerLimits(max_speed=1.5)), options) == 3


@pytest.mark.slow
def test_a_tip_with_the_yumi_limits_keeps_them_at_every_step() -> None:
    """The square tipped onto its side and 0.3 m to the right by a YuMi standing at
    (0.15, 0.3): the plan passes verify, rule 6 included, and every move is within
    1.5 m/s, every finger in its arm's reach, finger 0 never 0.2 m right of finger 1."""
    limits = YUMI.limits((0.15, 0.3))
    scenario = dataclasses.replace(_square(limits, goal=Pose(0.3, 0.1, math.pi / 2)),
                                   fingers=Fingers(2, 10.0, limits))
    scenario = dataclasses.replace(scenario, planner=scenario.planner.with_overrides(
        slices=4, slice_range=(0.0, math.pi / 2)))
    result = dataclasses.replace(plan(scenario), finger_limits=limits)
    assert result.status == "solved"
    verification = verify_plan(result, scenario)
    assert verification.passed
    assert {"finger in workspace", "finger speed", "finger order"} <= {
        c.name for c in verification.checks}
    positions = np.array([[f.position for f in s.fingers] for s in result.steps])
    assert np.linalg.norm(np.diff(positions, axis=0), axis=2).max() <= 0.15 + 1e-6
    assert (positions[:, 0, 0] - positions[:, 1, 0]).max() <= 0.2 + 1e-6
    for c, workspace in enumerate(limits.workspaces or ()):
        reach = Polygon(workspace).buffer(1e-6)
        assert all(reach.contains(Point(p)) for p in positions[:, c])
