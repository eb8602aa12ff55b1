"""Motions that rest on the environment (issue #17): ``lowered``, ``supported`` and the
``land`` try of vimiqp.motion.proposals, by their geometric outcomes.

The square of tests/scenes.py (0.2 m, centred on its body origin) in the 2 x 1 m box,
with a 0.3 m ledge on the right as in tests/motion/test_proposals.py. Poses are (x, y,
theta), world frame, metres and radians.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from shapely.geometry import Point, Polygon, box

from tests.scenes import BOX, square_scenario
from vimiqp.geometry.collision import free_space, object_polygon, penetration_depth
from vimiqp.geometry.polygons import to_world
from vimiqp.motion.proposals import Edge, EdgeTries, with_rest
from vimiqp.motion.sampling import (
    LANDING_PRECISION,
    MOTION_TOLERANCE,
    first_collision,
    lowered,
    supported,
)
from vimiqp.options import PlannerOptions
from vimiqp.roadmap import Region
from vimiqp.scenario import Environment, Pose

TURN = math.pi / 4
HALF_DIAGONAL = 0.1 * math.sqrt(2)
LEDGE = Environment(BOX.boundary, (((0.3, 0.0), (1.0, 0.0), (1.0, 0.3), (0.3, 0.3)),))
SHAPE = square_scenario().object
IN_AIR = (-0.4, 0.6, 0.0)
ON_FLOOR = (0.0, 0.1, 0.0)
SNAP = PlannerOptions().contact_snap


def _region(theta: float, x0: float, y0: float, x1: float, y1: float, index: int) -> Region:
    polygon = box(x0, y0, x1, y1)
    return Region(index, index, theta, polygon, (polygon.centroid.x, polygon.centroid.y))


HERE = _region(0.0, -0.9, 0.1, 0.9, 0.9, 0)
TURNED = _region(TURN, -1 + HALF_DIAGONAL, HALF_DIAGONAL, 1 - HALF_DIAGONAL,
                 1 - HALF_DIAGONAL, 1)
LEFT = _region(0.0, -0.9, 0.1, -0.2, 0.9, 1)  # the left part of HERE, same orientation


def _tries(current: tuple[float, float, float], there: Region, goal: Pose | None = None,
           plane: str = "sagittal", **options: object) -> EdgeTries:
    scenario = square_scenario(plane=plane)  # type: ignore[arg-type]
    if goal is not None:
        scenario = dataclasses.replace(scenario, goal=goal)
    edge = Edge(scenario, PlannerOptions().with_overrides(**options), free_space(BOX),
                HERE, HERE if goal is not None else there, goal is not None)
    return EdgeTries(edge, current, np.random.default_rng(0))


def _bottom(pose: np.ndarray) -> float:
    return float(np.min(to_world(np.asarray(SHAPE.vertices, dtype=float), tuple(pose))[:, 1]))


# --- lowered and supported ---


@pytest.mark.parametrize(("environment", "x", "floor"), [(BOX, -0.4, 0.0), (LEDGE, 0.6, 0.3),
                                                         (LEDGE, 0.35, 0.3)])
def test_lowered_lands_on_what_is_below_without_sinking(environment, x, floor) -> None:
    """Straight down until the square's bottom touches the floor or the ledge (at 0.35
    only its bottom-left corner region overhangs: it still lands on the ledge)."""
    free = free_space(environment)
    pose = lowered(free, SHAPE, (x, 0.8, 0.0))
    assert pose is not None and pose[0] == x and pose[2] == 0.0
    assert _bottom(np.asarray(pose)) == pytest.approx(floor, abs=2 * LANDING_PRECISION)
    assert penetration_depth(free, object_polygon(SHAPE, pose)) <= LANDING_PRECISION


def test_lowered_tilted_square_lands_on_its_lowest_corner() -> None:
    pose = lowered(free_space(BOX), SHAPE, (0.0, 0.7, TURN))
    assert pose is not None
    assert pose[1] == pytest.approx(HALF_DIAGONAL, abs=2 * LANDING_PRECISION)


def test_a_resting_pose_stays_where_it_is() -> None:
    pose = lowered(free_space(BOX), SHAPE, ON_FLOOR)
    assert pose is not None and pose == pytest.approx(ON_FLOOR, abs=2 * LANDING_PRECISION)


def test_supported_means_resting_on_something_below() -> None:
    """On the floor and on the ledge: supported; in the air, or pressed against the
    ceiling or a wall only: not (the fingers would carry the whole weight)."""
    free, ledge = free_space(BOX), free_space(LEDGE)
    assert supported(free, SHAPE, ON_FLOOR, SNAP)
    assert supported(ledge, SHAPE, (0.6, 0.4 + SNAP / 2, 0.0), SNAP)
    assert not supported(free, SHAPE, IN_AIR, SNAP)
    assert not supported(free, SHAPE, (0.0, 0.9, 0.0), SNAP)  # against the ceiling
    assert not supported(free, SHAPE, (-0.9, 0.5, 0.0), SNAP)  # against the left wall


# --- the try order ---


@pytest.mark.slow
def test_a_turn_in_the_air_tries_to_land_before_the_random_motions() -> None:
    kinds = [_tries(IN_AIR, TURNED).kind(a) for a in range(12)]
    assert kinds == ["support0", "support0", "support1", "support1", "straight", "straight",
                     "pivot", "pivot", "land", "land", "random", "random"]


def test_a_move_in_the_air_without_a_turn_lands_before_the_random_motions() -> None:
    kinds = [_tries(IN_AIR, LEFT).kind(a) for a in range(8)]
    assert kinds == ["straight", "straight", "pivot", "pivot", "land", "land",
                     "random", "random"]


@pytest.mark.parametrize("current", [ON_FLOOR, IN_AIR])
def test_no_landing_on_the_floor_in_the_traversal_plane_or_when_switched_off(current) -> None:
    for tries in (_tries(ON_FLOOR, TURNED), _tries(current, TURNED, plane="traversal"),
                  _tries(current, TURNED, land_samples=False)):
        assert "land" not in tries.kinds


# --- the motions ---


def test_landing_then_pivot_keeps_a_corner_on_the_floor() -> None:
    """Down to the floor at the same x and angle, then a turn about the bottom-left
    vertex, which stays on the floor; every knot collision-free; ends in the next region."""
    tries = _tries(IN_AIR, TURNED)
    motion = tries.motion(8)
    assert motion is not None and tries.motion(9) is motion
    assert first_collision(free_space(BOX), SHAPE, IN_AIR, motion.poses) is None
    down = motion.poses[np.abs(motion.poses[:, 2]) <= 1e-12]
    assert np.allclose(down[:, 0], IN_AIR[0]) and np.all(np.diff(down[:, 1]) < 0)
    assert down[-1, 1] == pytest.approx(0.1, abs=1e-9)
    corner = np.array([IN_AIR[0] - 0.1, 0.0])
    for pose in motion.poses[motion.poses[:, 2] > 1e-12]:
        assert np.allclose(to_world(np.asarray(SHAPE.vertices, dtype=float), tuple(pose))[0],
                           corner, atol=1e-9)
    assert motion.target[2] == pytest.approx(TURN)
    assert TURNED.polygon.buffer(1e-9).covers(Point(motion.target[:2]))


def test_a_landing_rests_on_the_floor_not_in_the_air() -> None:
    """The odd try of a landing rests where the square touches down, with the floor
    carrying it, so a finger under it can get out before the turn; the rest in the air
    that other tries take would hold it on the fingers alone."""
    motion = _tries(IN_AIR, TURNED).motion(9)
    assert motion is not None
    knots = with_rest(IN_AIR, motion, 4)
    down = knots[:motion.rest_at]
    assert np.allclose(down[:, 0], IN_AIR[0]) and np.all(np.diff(down[:, 1]) < 0)
    rest = knots[motion.rest_at:motion.rest_at + 4]
    assert np.allclose(rest, down[-1], atol=0) and rest[0][1] == pytest.approx(0.1, abs=1e-9)
    assert supported(free_space(BOX), SHAPE, tuple(rest[0]), SNAP)
    assert np.array_equal(knots[motion.rest_at + 4:], motion.poses[motion.rest_at:])
    assert not np.allclose(knots[0], IN_AIR)  # it starts moving at once


def test_landing_on_a_goal_edge_sets_down_and_slides_to_the_goal() -> None:
    """The set-down of the seed-1 failure: lowered onto the floor, then slid along it to
    the goal exactly, every knot after the landing touching the floor within the snap.
    The goal rests on the floor, so the landing is the first try (``goal_first``)."""
    goal = Pose(0.4, 0.1, 0.0)
    tries = _tries(IN_AIR, HERE, goal=goal)
    assert tries.kinds[:3] == ("land", "straight", "pivot")
    motion = tries.motion(0)
    assert motion is not None
    assert motion.poses[-1] == pytest.approx(goal.as_tuple(), abs=1e-12)
    landed = int(np.argmax(motion.poses[:, 1] <= 0.1 + SNAP))
    assert np.all(np.abs([_bottom(p) for p in motion.poses[landed:]]) <= MOTION_TOLERANCE)
    assert np.all(np.diff(motion.poses[landed:, 0]) > 0)


def test_landing_that_would_leave_the_next_region_is_not_proposed() -> None:
    """From the right, into LEFT: down to the floor, then along it to the nearest point
    of LEFT; a region that ends above the floor gets no landing motion."""
    motion = _tries((0.3, 0.6, 0.0), LEFT).motion(4)
    assert motion is not None and motion.target == pytest.approx((-0.2, 0.1, 0.0), abs=1e-9)
    assert np.all(motion.poses[:, 0] >= -0.2 - 1e-12)
    floating = _region(0.0, -0.9, 0.4, -0.2, 0.9, 1)
    assert _tries((0.3, 0.6, 0.0), floating).motion(4) is None
    assert _tries(IN_AIR, floating).motion(4) is None


# --- from a rest, to a rest ---

# A current region whose bottom is cut by a slant beyond x = 0.2 (a convex piece of C-free
# whose lower edge is not the floor), and a next region at the same angle that reaches down
# to the floor: the overlap's nearest point (0.3, 0.2) is 0.1 m in the air above the floor.
SLANTED = Region(0, 0, 0.0, Polygon([(-0.9, 0.1), (0.2, 0.1), (0.6, 0.5), (0.6, 0.9),
                                     (-0.9, 0.9)]), (0.0, 0.5))
BELOW = _region(0.0, 0.3, 0.1, 0.85, 0.85, 1)


def _from_rest(there: Region, ground: bool = True) -> EdgeTries:
    options = PlannerOptions(ground_samples=ground)
    edge = Edge(square_scenario(), options, free_space(BOX), SLANTED, there, False)
    return EdgeTries(edge, ON_FLOOR, np.random.default_rng(0))


def test_a_move_from_a_rest_first_tries_to_end_resting() -> None:
    """ground: the straight line's target (0.3, 0.2) lowered onto the floor; the whole
    motion stays on the floor and ends in the next region."""
    tries = _from_rest(BELOW)
    assert tries.kinds[:2] == ("ground", "straight")
    motion = tries.motion(0)
    assert motion is not None and tries.motion(2) is not None
    assert tries.motion(2).target == pytest.approx((0.3, 0.2, 0.0))  # type: ignore[union-attr]
    assert motion.target == pytest.approx((0.3, 0.1, 0.0), abs=1e-9)
    assert np.allclose(motion.poses[:, 1], 0.1, atol=1e-9)
    assert BELOW.polygon.buffer(1e-9).covers(Point(motion.target[:2]))


def test_ground_tries_are_off_by_default() -> None:
    assert _from_rest(BELOW, ground=False).kinds[:2] == ("straight", "pivot")


def test_no_ground_try_where_the_straight_line_already_ends_resting() -> None:
    """Into RIGHT-of-the-floor at x >= 0.25 without the slant: its nearest point rests."""
    edge = Edge(square_scenario(), PlannerOptions(ground_samples=True), free_space(BOX), HERE,
                _region(0.0, 0.25, 0.1, 0.85, 0.85, 1), False)
    assert "ground" not in EdgeTries(edge, ON_FLOOR, np.random.default_rng(0)).kinds


def test_a_turn_from_a_rest_pivots_on_the_floor_then_slides_to_the_rest_below_the_target(
        ) -> None:
    """Into a 45-degree region: the straight line would sink a corner; ground turns about
    the bottom-left vertex, then slides on that corner to (0.3, 0.1414), every knot on the
    floor and collision-free."""
    tilted = _region(TURN, 0.3, HALF_DIAGONAL, 0.85, 0.85, 1)
    tries = _from_rest(tilted)
    assert tries.kinds[0] == "ground"
    motion = tries.motion(0)
    assert motion is not None
    assert motion.target == pytest.approx((0.3, HALF_DIAGONAL, TURN), abs=1e-9)
    assert first_collision(free_space(BOX), SHAPE, ON_FLOOR, motion.poses) is None
    assert np.all(np.abs([_bottom(p) for p in motion.poses]) <= 1e-9)
