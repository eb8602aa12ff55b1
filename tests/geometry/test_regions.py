"""Convex decomposition: pieces are convex, CCW, non-degenerate and tile the input."""

from __future__ import annotations

import math

import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import MultiPolygon, Point, Polygon, box

from vimiqp.geometry.regions import convex_pieces


def assert_exact_convex_cover(geometry, pieces) -> None:
    for piece in pieces:
        assert piece.exterior.is_ccw
        assert piece.area > 1e-12
        assert piece.convex_hull.area - piece.area <= 1e-12 * max(1.0, piece.area)
        assert geometry.buffer(1e-9).covers(piece)
    assert sum(p.area for p in pieces) == pytest.approx(geometry.area, rel=1e-9, abs=1e-12)
    # no overlaps: the union is as large as the sum
    assert shapely.union_all(pieces).area == pytest.approx(geometry.area, rel=1e-9, abs=1e-12)


def test_convex_polygon_stays_one_piece():
    hexagon = Point(0, 0).buffer(1.0, quad_segs=2)
    pieces = convex_pieces(hexagon)
    assert len(pieces) == 1
    assert pieces[0].area == pytest.approx(hexagon.area, rel=1e-12)


def test_l_shape_is_two_pieces():
    ell = Polygon([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)])
    pieces = convex_pieces(ell)
    assert len(pieces) == 2
    assert_exact_convex_cover(ell, pieces)


def test_square_with_square_hole_is_four_pieces():
    frame = box(0, 0, 10, 10).difference(box(3, 3, 6, 6))
    pieces = convex_pieces(frame)
    assert len(pieces) == 4  # the minimum for a frame: each reflex corner needs a cut
    assert_exact_convex_cover(frame, pieces)


def test_multipolygon_and_empty_input():
    two = MultiPolygon([box(0, 0, 1, 1), box(2, 0, 3, 1)])
    assert len(convex_pieces(two)) == 2
    assert convex_pieces(Polygon()) == ()


@st.composite
def boxes_with_holes(draw):
    width, height = draw(st.floats(1.0, 5.0)), draw(st.floats(1.0, 5.0))
    outer = box(0, 0, width, height)
    holes = []
    for _ in range(draw(st.integers(0, 4))):
        x, y = draw(st.floats(0.0, width - 0.2)), draw(st.floats(0.0, height - 0.2))
        holes.append(box(x, y, x + draw(st.floats(0.1, 1.0)), y + draw(st.floats(0.1, 1.0))))
    return outer.difference(shapely.union_all(holes)) if holes else outer


@settings(max_examples=25, deadline=None, derandomize=True)
@given(geometry=boxes_with_holes())
def test_boxes_with_holes_tile_exactly(geometry):
    assert_exact_convex_cover(geometry, convex_pieces(geometry))


@settings(max_examples=25, deadline=None, derandomize=True)
@given(radii=st.lists(st.floats(0.2, 1.0), min_size=5, max_size=14))
def test_star_polygons_tile_exactly(radii):
    n = len(radii)
    star = Polygon([(r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n))
                    for k, r in enumerate(radii)])
    pieces = convex_pieces(star)
    assert_exact_convex_cover(star, pieces)
    assert len(pieces) <= n - 2  # never worse than the triangulation


hull_coords = st.floats(-0.15, 0.15, allow_nan=False)
convex_objects = st.lists(st.tuples(hull_coords, hull_coords), min_size=3, max_size=8).map(
    lambda pts: Polygon(pts).convex_hull).filter(lambda h: h.geom_type == "Polygon"
                                                 and h.area > 1e-3)
obstacles = st.lists(st.tuples(st.floats(0.1, 1.2), st.floats(0.1, 0.8), st.floats(0.05, 0.3)),
                     max_size=3)


@settings(max_examples=15, deadline=None, derandomize=True)
@given(hull=convex_objects, theta=st.floats(-math.pi / 2, math.pi / 2),
       width=st.floats(0.8, 1.6), height=st.floats(0.6, 1.2), boxes=obstacles)
def test_regions_of_random_cfree_slices_are_convex_and_cover_them(hull, theta, width, height,
                                                                 boxes):
    from vimiqp.geometry.cfree import cfree_slice
    from vimiqp.scenario import Environment, ObjectShape, Pose, Scenario

    obs = tuple(((x, y), (x + s, y), (x + s, y + s), (x, y + s)) for x, y, s in boxes
                if x + s < width and y + s < height)
    env = Environment(((0.0, 0.0), (width, 0.0), (width, height), (0.0, height)), obs)
    vertices = tuple(hull.exterior.coords)[:-1]
    pose = Pose(0.5, 0.5, 0.0)
    free = cfree_slice(Scenario("p", "sagittal", ObjectShape(vertices), env, pose, pose), theta)
    assert_exact_convex_cover(free, convex_pieces(free))
