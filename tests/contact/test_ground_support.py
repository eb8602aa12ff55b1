"""Table friction over the object's area (issue #13, traversal plane): the support points
carry the weight of a uniform plate, so their load centre is the centre of mass and a
long slab resists turning as a plate does. The paper's vertex model stays an option."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from tests.scenes import rectangle
from vimiqp.contact.environment import support_points

SLAB = rectangle(1.0, 0.1)
U_SHAPE = ((0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.6, 1.0), (0.6, 0.3), (0.4, 0.3), (0.4, 1.0),
           (0.0, 1.0))


def _plate_mean_distance(vertices: tuple[tuple[float, float], ...], centre: np.ndarray,
                         n: int = 600) -> float:
    """Mean distance (m) from ``centre`` over a uniform plate (midpoint rule on a grid)."""
    poly = Polygon(vertices)
    minx, miny, maxx, maxy = poly.bounds
    xs = minx + (np.arange(n) + 0.5) * (maxx - minx) / n
    ys = miny + (np.arange(n) + 0.5) * (maxy - miny) / n
    gx, gy = np.meshgrid(xs, ys)
    inside = shapely.contains_xy(poly, gx, gy)
    return float(np.mean(np.hypot(gx[inside] - centre[0], gy[inside] - centre[1])))


@pytest.mark.parametrize("vertices", [SLAB, U_SHAPE])
def test_area_support_carries_the_whole_load_at_the_centre_of_mass(vertices) -> None:  # type: ignore[no-untyped-def]
    points, weights = support_points(vertices, "area")
    poly = Polygon(vertices)
    assert float(np.sum(weights)) == pytest.approx(1.0, abs=1e-12)
    assert np.all(weights > 0)
    assert weights @ points == pytest.approx([poly.centroid.x, poly.centroid.y], abs=1e-12)
    assert all(poly.contains(Polygon([p, p + 1e-9, p + [0, 1e-9]])) for p in points)


def test_a_long_slab_resists_turning_about_its_middle_as_a_plate_does() -> None:
    """Friction torque of a slab spun about its centre, per mu m g: the mean distance of
    its load from the centre. A plate 1 x 0.1 m: about 0.25 m; the vertex model puts
    all of the load at the ends (0.502 m), twice the plate's resistance."""
    centre = np.zeros(2)
    plate = _plate_mean_distance(SLAB, centre)
    for mode, expected in (("area", plate), ("vertices", float(np.hypot(0.5, 0.05)))):
        points, weights = support_points(SLAB, mode)
        lever = float(weights @ np.hypot(points[:, 0], points[:, 1]))
        assert lever == pytest.approx(expected, rel=0.03), mode
    assert plate == pytest.approx(0.2525, abs=0.005)


def test_the_vertex_model_loads_each_vertex_equally() -> None:
    points, weights = support_points(U_SHAPE, "vertices")
    assert points.tolist() == [list(v) for v in U_SHAPE]
    assert weights == pytest.approx(np.full(8, 1 / 8))
