"""``goal_first`` (issue #17): on an edge into the goal's region, the tries from whose end
the straight line to the goal pose is free go first, shortest first; on the goal edge, an
object touching nothing whose goal rests on a support lands first.

The square of tests/scenes.py (0.2 m, centred on its body origin) in the 2 x 1 m box,
with a 0.3 m ledge on the right as in tests/motion/test_proposals.py. Poses are (x, y,
theta), world frame, metres and radians.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from shapely.geometry import box

from tests.scenes import BOX, square_scenario
from vimiqp.geometry.collision import free_space
from vimiqp.motion.proposals import Edge, EdgeTries
from vimiqp.motion.sampling import Motion, build_motion
from vimiqp.motion.try_order import goal_first
from vimiqp.options import PlannerOptions
from vimiqp.roadmap import Region
from vimiqp.scenario import Environment, Pose

LEDGE = Environment(BOX.boundary, (((0.3, 0.0), (1.0, 0.0), (1.0, 0.3), (0.3, 0.3)),))
SHAPE = square_scenario().object
KINDS = ("support0", "support1", "straight", "pivot")


def _region(x0: float, y0: float, x1: float, y1: float, index: int) -> Region:
    polygon = box(x0, y0, x1, y1)
    return Region(index, index, 0.0, polygon, (polygon.centroid.x, polygon.centroid.y))


HERE = _region(-0.9, 0.1, 0.9, 0.9, 0)
THERE = _region(-0.9, 0.4, 0.9, 0.9, 1)  # the goal's region: above the ledge
GOAL = Pose(0.6, 0.45, 0.0)  # in the air above the ledge


def _made(ends: dict[str, tuple[tuple[float, float, float], int]]) -> dict[str, Motion | None]:
    """Motions of ``knots`` copies of their end (only the end and the count matter)."""
    made: dict[str, Motion | None] = {kind: None for kind in KINDS}
    for kind, (end, knots) in ends.items():
        made[kind] = Motion(np.array([end] * knots), end, end, "straight")
    return made


def _edge(into_goal_region: bool = True, **options: object) -> Edge:
    scenario = dataclasses.replace(square_scenario(LEDGE), goal=GOAL)
    return Edge(scenario, PlannerOptions().with_overrides(**options), free_space(LEDGE), HERE,
                THERE, False, enters_goal_region=into_goal_region)


def test_the_shortest_motion_that_sees_the_goal_goes_first() -> None:
    """Both supports and the straight line end in the goal's region with the goal in
    sight; the 3-knot straight line comes first, then the supports by length (the
    shorter second one before the first), then the pivot, which was not made."""
    made = _made({"support0": ((0.0, 0.5, 0.0), 19), "support1": ((0.2, 0.5, 0.0), 12),
                  "straight": ((-0.2, 0.5, 0.0), 3)})
    assert goal_first(_edge(), KINDS, made) == ("straight", "support1", "support0", "pivot")


@pytest.mark.parametrize(("into_goal_region", "options"), [
    (False, {}), (True, {"goal_first": False})])
def test_the_order_stays_off_the_goal_region_or_with_the_option_off(into_goal_region,
                                                                    options) -> None:
    made = _made({"support0": ((0.0, 0.5, 0.0), 19), "straight": ((-0.2, 0.5, 0.0), 3)})
    assert goal_first(_edge(into_goal_region, **options), KINDS, made) == KINDS


def test_a_motion_whose_line_to_the_goal_collides_or_that_ends_elsewhere_keeps_its_place(
        ) -> None:
    """From (-0.5, 0.25) the line to the goal cuts the ledge's corner (0.3, 0.3); that end
    also lies below the goal's region. From (0.0, 0.2) the line is free, but the end is
    outside the region too. Only the support that ends in the region moves first."""
    free, options = free_space(LEDGE), PlannerOptions()
    assert build_motion(free, SHAPE, (-0.5, 0.25, 0.0), (-0.5, 0.25, 0.0), GOAL.as_tuple(),
                        "straight", options) is None
    assert build_motion(free, SHAPE, (-0.5, 0.5, 0.0), (-0.5, 0.5, 0.0), GOAL.as_tuple(),
                        "straight", options) is not None
    made = _made({"straight": ((-0.5, 0.25, 0.0), 3), "pivot": ((0.0, 0.2, 0.0), 3),
                  "support1": ((-0.5, 0.5, 0.0), 30)})
    assert goal_first(_edge(), KINDS, made) == ("support1", "support0", "straight", "pivot")


def _goal_tries(goal: Pose, **options: object) -> EdgeTries:
    scenario = dataclasses.replace(square_scenario(), goal=goal)
    edge = Edge(scenario, PlannerOptions().with_overrides(**options), free_space(BOX), HERE,
                HERE, True)
    return EdgeTries(edge, (-0.4, 0.6, 0.0), np.random.default_rng(0))


def test_an_object_in_the_air_lands_first_when_the_goal_rests_on_the_floor() -> None:
    """The goal edge of the T unpeg: set down, then slid along the floor to the goal,
    before the straight line that carries it through the air onto it. A goal in the air,
    or the option off, keeps the landing after the straight line and the pivot."""
    assert _goal_tries(Pose(0.4, 0.1, 0.0)).kinds[:3] == ("land", "straight", "pivot")
    assert _goal_tries(Pose(0.4, 0.5, 0.0)).kinds[:3] == ("straight", "pivot", "land")
    assert _goal_tries(Pose(0.4, 0.1, 0.0), goal_first=False).kinds[:3] == \
        ("straight", "pivot", "land")
