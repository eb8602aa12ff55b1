"""Collision checks: free space, world-frame outlines, penetration depth, free poses."""

from __future__ import annotations

import math

import pytest
from shapely.geometry import MultiPolygon, Polygon, box

from tests.scenes import BOX
from tests.scenes import SQUARE as SQUARE_OUTLINE
from vimiqp.errors import GeometryError
from vimiqp.geometry.collision import free_space, object_polygon, penetration_depth, pose_is_free
from vimiqp.scenario import Environment, ObjectShape, Pose

SQUARE = ObjectShape(SQUARE_OUTLINE)
FREE = free_space(BOX)


def test_free_space_subtracts_obstacles():
    env = Environment(BOX.boundary, (((0.0, 0.4), (0.2, 0.4), (0.2, 0.6), (0.0, 0.6)),))
    free = free_space(env)
    assert isinstance(free, Polygon) and len(free.interiors) == 1
    assert free.area == pytest.approx(2.0 - 0.04)


def test_free_space_split_by_a_wall_is_a_multipolygon():
    wall = ((-0.1, 0.0), (0.1, 0.0), (0.1, 1.0), (-0.1, 1.0))
    assert isinstance(free_space(Environment(BOX.boundary, (wall,))), MultiPolygon)


def test_free_space_rejects_a_bow_tie():
    with pytest.raises(GeometryError, match="not a simple polygon"):
        free_space(Environment(((0, 0), (1, 1), (1, 0), (0, 1))))


def test_object_polygon_is_position_plus_rotated_body_point():
    tri = ObjectShape(((0.0, 0.0), (0.2, 0.0), (0.0, 0.1)))
    world = object_polygon(tri, Pose(1.0, 2.0, math.pi / 2))
    expected = [1.0, 2.0, 1.0, 2.2, 0.9, 2.0]
    assert [c for xy in world.exterior.coords[:3] for c in xy] == pytest.approx(expected)
    assert object_polygon(tri, (1.0, 2.0, math.pi / 2)).equals(world)


@pytest.mark.parametrize(("y", "depth"), [(0.5, 0.0), (0.1, 0.0), (0.09, 0.01), (-0.05, 0.15)])
def test_depth_of_a_square_sinking_into_the_floor(y, depth):
    assert penetration_depth(FREE, object_polygon(SQUARE, (0.0, y, 0.0))) == pytest.approx(depth)


def test_touching_up_to_rounding_is_free():
    for theta in (math.pi / 2, -math.pi / 2, math.pi, 3 * math.pi / 2):
        assert penetration_depth(FREE, object_polygon(SQUARE, (0.9, 0.1, theta))) < 1e-12


def test_turned_corner_into_the_floor():
    depth = penetration_depth(FREE, object_polygon(SQUARE, (0.0, 0.1, math.pi / 4)))
    assert depth == pytest.approx(0.1 * math.sqrt(2) - 0.1)


def test_swallowed_obstacle_counts_by_its_inscribed_circle():
    env = Environment(BOX.boundary, (((0.0, 0.45), (0.04, 0.45), (0.04, 0.55), (0.0, 0.55)),))
    depth = penetration_depth(free_space(env), object_polygon(SQUARE, (0.0, 0.5, 0.0)))
    assert depth == pytest.approx(0.02, rel=1e-2)  # half the obstacle's width


def test_body_beyond_the_boundary_and_empty_free_space():
    assert penetration_depth(FREE, object_polygon(SQUARE, (3.0, 0.5, 0.0))) == pytest.approx(2.1)
    assert penetration_depth(Polygon(), box(0, 0, 1, 1)) == math.inf


def test_pose_is_free_uses_the_tolerance():
    assert pose_is_free(FREE, SQUARE, Pose(0.0, 0.1 - 5e-7, 0.0))
    assert not pose_is_free(FREE, SQUARE, Pose(0.0, 0.1 - 5e-6, 0.0))
    assert pose_is_free(FREE, SQUARE, Pose(0.0, 0.1 - 5e-6, 0.0), tolerance=1e-5)


def test_fixtures_rest_on_the_floor(square_on_floor, rectangle_in_box):
    for scenario in (square_on_floor, rectangle_in_box):
        free = free_space(scenario.environment)
        for pose in (scenario.start, scenario.goal):
            body = object_polygon(scenario.object, pose)
            assert pose_is_free(free, scenario.object, pose)
            assert body.bounds[1] == pytest.approx(0.0, abs=1e-12)
    assert square_on_floor.start == square_on_floor.goal
