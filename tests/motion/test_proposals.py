"""The try order of a roadmap edge (vimiqp.motion.proposals.EdgeTries), pinned down.

Tries come in pairs (the planner rests the object before the odd one of each pair);
by default the pairs are straight, pivot, then random. A sagittal edge that turns an
object touching nothing first tries the two supported pivots. A pair's deterministic
motion is made once; random tries draw anew. Regions here are hand-made boxes of
body-origin positions; the object is the 0.2 m square of tests/scenes.py.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from shapely.geometry import Point, Polygon, box

from tests.scenes import BOX, square_scenario
from vimiqp.finger_limits import FingerLimits
from vimiqp.geometry.collision import free_space
from vimiqp.geometry.polygons import to_world
from vimiqp.motion.proposals import Edge, EdgeTries, paced_for_fingers, with_rest
from vimiqp.motion.sampling import Motion, supported
from vimiqp.motion.try_order import pivot_first
from vimiqp.options import PlannerOptions
from vimiqp.roadmap import Region
from vimiqp.scenario import Environment, Fingers, Pose

TURN = math.pi / 4
HALF_DIAGONAL = 0.1 * math.sqrt(2)
# A 0.3 m ledge on the right of the box: its corner (0.3, 0.3) is where the square can
# rest a vertex to pivot about while it is in the air.
LEDGE = Environment(BOX.boundary, (((0.3, 0.0), (1.0, 0.0), (1.0, 0.3), (0.3, 0.3)),))
ON_FLOOR = (0.0, 0.1, 0.0)
IN_AIR = (0.2, 0.6, 0.0)
DEFAULT = ["straight", "straight", "pivot", "pivot"]
PIVOT_FIRST = ["pivot", "pivot", "straight", "straight"]
AIRBORNE = ["support0", "support0", "support1", "support1"] + DEFAULT


def _region(theta: float, x0: float, y0: float, x1: float, y1: float, index: int = 0
            ) -> Region:
    polygon = box(x0, y0, x1, y1)
    return Region(index, index, theta, polygon, (polygon.centroid.x, polygon.centroid.y))


HERE = _region(0.0, -0.9, 0.1, 0.9, 0.9)  # the square's C-free at theta = 0 in the box
TURNED = _region(TURN, -1 + HALF_DIAGONAL, HALF_DIAGONAL, 1 - HALF_DIAGONAL, 1 - HALF_DIAGONAL, 1)
RIGHT = _region(0.0, 0.3, 0.1, 0.9, 0.9, 1)  # the right part of HERE, same orientation
# TURNED cut at y = 0.2 into two regions of one slice: HIGH above, LOW along the floor
HIGH = _region(TURN, -1 + HALF_DIAGONAL, 0.2, 1 - HALF_DIAGONAL, 1 - HALF_DIAGONAL, 2)
LOW = _region(TURN, -1 + HALF_DIAGONAL, HALF_DIAGONAL, 1 - HALF_DIAGONAL, 0.2, 3)
# the turned slice's piece whose lower edge rises to the right of x = -0.1: the pivot
# about the bottom-left vertex ends in it, the straight line's target is above the floor
_RISING = Polygon([(-1 + HALF_DIAGONAL, HALF_DIAGONAL), (-0.1, HALF_DIAGONAL), (0.1, 0.3),
                   (-1 + HALF_DIAGONAL, 0.3)])
RISING = Region(4, 4, TURN, _RISING, (_RISING.centroid.x, _RISING.centroid.y))


def _tries(current: tuple[float, float, float], there: Region = TURNED,
           environment: Environment = BOX, goal: Pose | None = None, seed: int = 0,
           siblings: tuple[Region, ...] = (), **options: object) -> EdgeTries:
    scenario = square_scenario(environment)
    if goal is not None:
        scenario = dataclasses.replace(scenario, goal=goal)
    # the landing tries: test_landing.py; the pivot first: its own tests below
    options = {"land_samples": False, "pivot_first": False, **options}
    edge = Edge(scenario, PlannerOptions().with_overrides(**options), free_space(environment),
                HERE, HERE if goal is not None else there, goal is not None, siblings)
    return EdgeTries(edge, current, np.random.default_rng(seed))


def _kinds(tries: EdgeTries, count: int = 12) -> list[str]:
    return [tries.kind(attempt) for attempt in range(count)]


def _vertices(pose: np.ndarray) -> np.ndarray:
    return to_world(np.asarray(square_scenario().object.vertices, dtype=float), tuple(pose))


# --- the order of the kinds ---


def test_turn_of_an_object_on_the_floor_tries_straight_pivot_then_random() -> None:
    """The straight line collides here (turning about its centre sinks a corner), so the
    pivot has no reason to come first."""
    assert _kinds(_tries(ON_FLOOR, pivot_first=True)) == DEFAULT + ["random"] * 8


@pytest.mark.parametrize(("straight_end", "pivot_end", "first"), [
    ((0.0, 0.4, math.pi / 2), (-0.2, 0.1, math.pi / 2), "pivot"),  # lifted off; stands
    ((0.0, 0.4, math.pi / 4), (-0.1, HALF_DIAGONAL, math.pi / 4), "straight"),  # on a vertex
    ((0.3, 0.1, math.pi / 2), (-0.2, 0.1, math.pi / 2), "straight"),  # the line ends resting
])
def test_the_pivot_comes_first_only_where_the_straight_line_lifts_off_and_it_stands(
        straight_end, pivot_end, first) -> None:
    """``pivot_first`` on made motions (only their ends matter): the square resting on
    the floor turns; the pivot pair comes first only when the straight line would leave it
    touching nothing and the pivot ends where it stands on its own (on a facet, its
    centre of mass above the span of the touching vertices), never with the option off."""
    def motion(end: tuple[float, float, float], kind: str) -> Motion:
        return Motion(np.array([end]), end, end, kind)  # type: ignore[arg-type]

    there = dataclasses.replace(TURNED, theta=straight_end[2])
    made = {"straight": motion(straight_end, "straight"), "pivot": motion(pivot_end, "pivot")}
    for on in (True, False):
        edge = Edge(square_scenario(), PlannerOptions(pivot_first=on), free_space(BOX), HERE,
                    there, False)
        kinds = pivot_first(edge, ON_FLOOR, ("straight", "pivot"), made)
        assert kinds[0] == (first if on else "straight")


def test_a_pivot_may_end_in_a_sibling_region_of_the_next_slice() -> None:
    """The next slice cut in two: the edge's region ``HIGH`` lies 0.2 m up, its sibling
    ``LOW`` along the floor. The straight line ends in HIGH with the square 5.9 cm off
    the floor; the pivot keeps a vertex on the floor at every knot and ends in LOW, so it
    is a motion of this edge only with LOW as a sibling (``Edge.siblings``), and the
    search then arrives in LOW (``Edge.arrival``). A try into a sibling comes after the
    tries into the edge's own region, the pivot first included."""
    alone = _tries(ON_FLOOR, there=HIGH, pivot_first=True)
    assert alone.kind(2) == "pivot" and alone.motion(2) is None  # its end is not in HIGH
    tries = _tries(ON_FLOOR, there=HIGH, siblings=(LOW,), pivot_first=True)
    assert _kinds(tries) == DEFAULT + ["random"] * 8
    straight, pivot = tries.motion(0), tries.motion(2)
    assert pivot is not None and straight is not None
    assert max(_vertices(p)[:, 1].min() for p in pivot.poses) < 1e-6
    assert tries.edge.arrival(pivot.target) is LOW
    assert _vertices(straight.poses[-1])[:, 1].min() == pytest.approx(0.2 - HALF_DIAGONAL)
    assert tries.edge.arrival(straight.target) is HIGH


def test_turn_of_an_object_in_the_air_tries_both_supports_first() -> None:
    assert _kinds(_tries(IN_AIR)) == AIRBORNE + ["random"] * 4
    assert _kinds(_tries(IN_AIR, pivot_first=True)) == AIRBORNE + ["random"] * 4  # not resting


def test_object_in_the_air_that_does_not_turn_has_no_support_tries() -> None:
    assert _kinds(_tries(IN_AIR, there=RIGHT)) == DEFAULT + ["random"] * 8


def test_traversal_plane_has_no_support_tries() -> None:
    """Without gravity nothing has to carry the object's weight while it turns."""
    scenario = square_scenario(plane="traversal")
    edge = Edge(scenario, PlannerOptions(), free_space(BOX), HERE, TURNED, False)
    assert _kinds(EdgeTries(edge, IN_AIR, np.random.default_rng(0))) == DEFAULT + ["random"] * 8


@pytest.mark.parametrize("current", [ON_FLOOR, IN_AIR])
def test_without_pivot_samples_only_the_straight_pair_comes_first(current) -> None:
    tries = _tries(current, pivot_samples=False)
    assert _kinds(tries) == ["straight", "straight"] + ["random"] * 10


def test_goal_edge_turns_to_the_goal_orientation() -> None:
    """The final edge's orientation is the goal's, not the (same) region's."""
    assert _kinds(_tries(IN_AIR, goal=Pose(0.2, 0.6, TURN))) == AIRBORNE + ["random"] * 4
    assert _kinds(_tries(IN_AIR, goal=Pose(0.5, 0.6, 0.0))) == DEFAULT + ["random"] * 8


def test_a_goal_edge_that_starts_at_the_goal_rests_one_knot_there() -> None:
    """A pivot can end exactly at the goal pose; the goal edge's straight try is then one
    rest knot at the goal (before, it was no motion, and a random try carried the block
    0.45 m up and back down: block-pivot, session 11)."""
    motion = _tries(ON_FLOOR, goal=Pose(*ON_FLOOR)).motion(0)
    assert motion is not None and motion.poses.shape == (1, 3)
    assert np.array_equal(motion.poses[0], ON_FLOOR) and motion.target == ON_FLOOR


# --- the motions of the tries ---


def test_a_pair_shares_its_motion_and_random_tries_draw_anew() -> None:
    tries = _tries(IN_AIR, environment=LEDGE)
    for first in (0, 2, 4):  # support0, support1, straight: all collision-free here
        motion = tries.motion(first)
        assert motion is not None and tries.motion(first + 1) is motion
    tries = _tries(IN_AIR, there=RIGHT)  # no turn: every random motion is free in the box
    random = [tries.motion(4), tries.motion(4), tries.motion(5)]
    assert all(m is not None for m in random)
    assert len({m.via for m in random if m is not None}) == 3


def test_supports_turn_about_the_ledge_corner_resting_pose_first() -> None:
    """support0 sets the square on the ledge (both bottom vertices on it), support1 hangs
    it by its bottom-right vertex; each then turns with that vertex on the corner."""
    tries = _tries(IN_AIR, environment=LEDGE)
    corner = np.array([0.3, 0.3])
    for attempt, vertex, via in ((0, 0, (0.4, 0.4, 0.0)), (2, 1, (0.2, 0.4, 0.0))):
        motion = tries.motion(attempt)
        assert motion is not None and motion.kind == "pivot"
        assert motion.via == pytest.approx(via)
        turning = [p for p in motion.poses if p[2] > 1e-9]
        assert turning and all(np.allclose(_vertices(p)[vertex], corner, atol=1e-9)
                               for p in turning)
        assert motion.target[2] == pytest.approx(TURN)
        assert TURNED.polygon.covers(Point(motion.target[:2]))


def test_a_support_reached_from_the_air_is_where_the_odd_try_rests() -> None:
    """support0 from the air: the square is carried onto the ledge, then turned about its
    corner. Its odd try rests on the ledge (three still knots at the support pose, where
    the ledge carries the square), not in the air before the approach; from a pose that
    rests already the rest stays at the start."""
    tries = _tries(IN_AIR, environment=LEDGE)
    motion = tries.motion(1)
    assert motion is not None and motion.rest_at > 0
    knots = with_rest(IN_AIR, motion, 3)
    assert len(knots) == len(motion.poses) + 3
    assert np.array_equal(knots[:motion.rest_at], motion.poses[:motion.rest_at])
    rest = knots[motion.rest_at:motion.rest_at + 3]
    assert np.allclose(rest, motion.via, atol=1e-12)  # the support pose, three times
    assert supported(free_space(LEDGE), square_scenario().object, tuple(rest[0]), 1e-3)
    assert np.array_equal(knots[motion.rest_at + 3:], motion.poses[motion.rest_at:])
    straight = _tries(IN_AIR, there=RIGHT).motion(1)  # no support on the way: rests first
    assert straight is not None and straight.rest_at == 0
    assert np.array_equal(with_rest(IN_AIR, straight, 2),
                          np.vstack([[IN_AIR, IN_AIR], straight.poses]))


def test_pivot_on_the_floor_keeps_a_bottom_vertex_in_place() -> None:
    """Turning CCW on the floor can only be about the bottom-left vertex (-0.1, 0)."""
    tries = _tries(ON_FLOOR)
    assert tries.motion(0) is None  # turning on the spot would sink a corner in the floor
    motion = tries.motion(2)
    assert motion is not None and motion.kind == "pivot"
    assert all(np.allclose(_vertices(p)[0], (-0.1, 0.0), atol=1e-9) for p in motion.poses)
    assert motion.target == pytest.approx((-0.1, HALF_DIAGONAL, TURN))


def test_straight_try_goes_to_the_nearest_point_of_the_next_region() -> None:
    motion = _tries(IN_AIR, there=RIGHT).motion(0)
    assert motion is not None and motion.kind == "straight"
    assert motion.target == pytest.approx((0.3, 0.6, 0.0))
    assert np.allclose(motion.poses[:, 1:], [0.6, 0.0]) and np.all(np.diff(motion.poses[:, 0]) > 0)


def test_random_tries_pass_through_the_current_region_into_the_next() -> None:
    tries = _tries(IN_AIR, there=RIGHT)
    for attempt in range(4, 7):
        motion = tries.motion(attempt)
        assert motion is not None and motion.kind in ("inside", "edge", "vertex")
        assert HERE.polygon.covers(Point(motion.via[:2]))
        assert RIGHT.polygon.covers(Point(motion.target[:2]))
        assert motion.poses[-1] == pytest.approx(motion.target)


# --- finger limits (issue #15) ---


@pytest.mark.slow
@pytest.mark.parametrize("speed", [0.5, 1.5])
def test_with_a_finger_speed_no_point_of_the_object_outruns_the_fingers(speed: float) -> None:
    """Every try of a turning edge, paced for fingers of ``speed`` m/s: each vertex of the
    square moves at most speed dt cos(pi/16) per step, the fingers' polygonal reach."""
    scenario = dataclasses.replace(square_scenario(), fingers=Fingers(
        2, 10.0, FingerLimits(max_speed=speed)))
    options = paced_for_fingers(scenario, PlannerOptions())
    assert options.max_step_translation < PlannerOptions().max_step_translation
    edge = Edge(scenario, options, free_space(BOX), HERE, TURNED, False)
    tries = EdgeTries(edge, ON_FLOOR, np.random.default_rng(0))
    reach = speed * options.dt * math.cos(math.pi / 16)
    moved = 0
    for attempt in range(8):
        motion = tries.motion(attempt)
        if motion is None:
            continue
        poses = np.vstack([ON_FLOOR, motion.poses])
        steps = [np.linalg.norm(_vertices(b) - _vertices(a), axis=1).max()
                 for a, b in zip(poses, poses[1:], strict=False)]
        assert max(steps) <= reach
        moved += 1
    assert moved >= 4


def test_without_a_speed_limit_the_pace_is_unchanged() -> None:
    assert paced_for_fingers(square_scenario(), PlannerOptions()) == PlannerOptions()


# --- time scaling (issue #17) ---


@pytest.mark.parametrize("attempt", [0, 2, 4])  # straight, pivot, random
def test_a_slower_try_keeps_the_path_with_twice_the_knots(attempt: int) -> None:
    """The straight line, the pivot on the floor and a random motion, each retimed with
    twice the knots: the same end, about twice the knots and a smaller largest
    acceleration (a quarter in the ideal; 0.4 here, the rounding of the knot counts; the
    pivot's first knots, within 2 mm of the floor, are settled flat, so its first real
    step is larger and its peak falls to 0.6 only)."""
    tries = _tries(ON_FLOOR, there=RIGHT) if attempt != 2 else _tries(ON_FLOOR)
    motion = tries.motion(attempt)
    assert motion is not None
    slower = tries.slower(attempt, motion, 2.0)
    assert slower is not None and slower.kind == motion.kind
    assert slower.poses[-1] == pytest.approx(motion.poses[-1], abs=1e-9)
    assert 2 * len(motion.poses) - 4 <= len(slower.poses) <= 2 * len(motion.poses) + 2
    start = np.asarray(ON_FLOOR)[None, :]

    def peak(poses: np.ndarray) -> float:
        padded = np.vstack([start, start, poses])
        return float(np.max(np.abs(padded[2:] - 2 * padded[1:-1] + padded[:-2])))

    assert peak(slower.poses) < (0.65 if attempt == 2 else 0.45) * peak(motion.poses)
