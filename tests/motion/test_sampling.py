"""The sampled poses of the motion level (paper Sec. IV-B, vimiqp.motion.sampling).

After the straight first try, the intermediate pose is drawn inside the current region
with probability p_inside, on one of its edges with p_edge and at one of its vertices
otherwise; the target is a uniform point of the regions' overlap. Each sample is
classified by geometry alone (at a vertex, on the boundary, or strictly inside), and
the fractions must match the options' probabilities within 5 binomial standard
deviations of a seeded draw.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from shapely.geometry import LineString, Point, Polygon, box

from vimiqp.motion.sampling import sample_target, sample_via
from vimiqp.options import PlannerOptions

N = 2500
# A convex pentagon with edges of very different lengths (CCW).
REGION = Polygon([(0.0, 0.0), (1.0, 0.0), (1.2, 0.5), (0.5, 1.0), (0.0, 0.6)])
CORNERS = np.asarray(REGION.exterior.coords)[:-1]
CURRENT = (0.4, 0.4, 0.3)
TARGET = (0.9, 0.2, 0.3)


def _within(fraction: float, p: float, n: int) -> bool:
    """``fraction`` of ``n`` draws is within 5 binomial standard deviations of ``p``."""
    return abs(fraction - p) <= 5 * math.sqrt(p * (1 - p) / n) + 1e-12


def _where(x: float, y: float) -> str:
    """vertex, edge or inside: where (x, y) is on REGION, by geometry alone."""
    if np.min(np.hypot(*(CORNERS - (x, y)).T)) < 1e-12:
        return "vertex"
    if REGION.exterior.distance(Point(x, y)) < 1e-12:
        return "edge"
    assert REGION.contains(Point(x, y)), (x, y)
    return "inside"


@functools.cache
def _draw(p_inside: float, p_edge: float) -> list[tuple[tuple[float, float, float], str]]:
    """N intermediate poses (tries 1..N) from one seeded generator, drawn once per module."""
    options = PlannerOptions(p_inside=p_inside, p_edge=p_edge)
    rng = np.random.default_rng(1)
    return [sample_via(REGION, CURRENT, TARGET, attempt, rng, options)
            for attempt in range(1, N + 1)]


@pytest.fixture
def default_draws() -> list[tuple[tuple[float, float, float], str]]:
    options = PlannerOptions()
    return _draw(options.p_inside, options.p_edge)


def test_first_try_is_the_midpoint_of_a_straight_line() -> None:
    via, kind = sample_via(REGION, CURRENT, TARGET, 0, np.random.default_rng(0),
                           PlannerOptions())
    assert kind == "straight" and via == pytest.approx((0.65, 0.3, 0.3))


def test_every_sample_lies_where_its_kind_says_at_the_current_orientation(default_draws
                                                                          ) -> None:
    for (x, y, theta), kind in default_draws:
        assert _where(x, y) == kind
        assert theta == CURRENT[2]


@pytest.mark.parametrize("p_inside, p_edge", [(0.5, 0.375), (0.2, 0.3), (0.0, 1.0)])
def test_fractions_inside_on_an_edge_and_at_a_vertex_follow_the_options(p_inside, p_edge
                                                                        ) -> None:
    draws = _draw(p_inside, p_edge)
    where = [_where(x, y) for (x, y, _), _ in draws]
    expected = {"inside": p_inside, "edge": p_edge, "vertex": 1 - p_inside - p_edge}
    for place, p in expected.items():
        assert _within(where.count(place) / N, p, N), (place, where.count(place) / N, p)


def test_the_defaults_are_the_papers_probabilities() -> None:
    options = PlannerOptions()
    assert (options.p_inside, options.p_edge) == (0.5, 0.375)


def test_inside_samples_are_uniform_over_the_area(default_draws) -> None:
    """The share of inside samples in the left half of the region is its share of area."""
    inside = [Point(x, y) for (x, y, _), kind in default_draws if kind == "inside"]
    left = REGION.intersection(box(-1.0, -1.0, 0.5, 2.0))
    share = left.area / REGION.area
    n = len(inside)
    assert _within(sum(left.covers(p) for p in inside) / n, share, n)


def test_edges_and_vertices_are_picked_uniformly_not_by_length(default_draws) -> None:
    """Each of the 5 edges gets 1/5 of the edge samples, whatever its length; each of the 5
    vertices 1/5 of the vertex samples."""
    edges = [LineString([CORNERS[k], CORNERS[(k + 1) % 5]]) for k in range(5)]
    on_edge = [Point(x, y) for (x, y, _), kind in default_draws if kind == "edge"]
    at_vertex = [(x, y) for (x, y, _), kind in default_draws if kind == "vertex"]
    for k in range(5):
        hits = sum(edges[k].distance(p) < 1e-12 for p in on_edge)
        assert _within(hits / len(on_edge), 0.2, len(on_edge)), (k, hits)
        hits = sum(np.allclose(v, CORNERS[k], atol=1e-12) for v in at_vertex)
        assert _within(hits / len(at_vertex), 0.2, len(at_vertex)), (k, hits)


def test_target_is_the_nearest_overlap_point_first_then_uniform_in_the_overlap() -> None:
    overlap = REGION.intersection(box(0.6, -1.0, 2.0, 2.0))
    rng = np.random.default_rng(3)
    first = sample_target(overlap, CURRENT, 1.0, 0, rng)
    assert first == pytest.approx((0.6, 0.4, 1.0))
    later = [sample_target(overlap, CURRENT, 1.0, 1, rng) for _ in range(1000)]
    assert all(overlap.covers(Point(x, y)) and theta == 1.0 for x, y, theta in later)
    right = overlap.intersection(box(0.9, -1.0, 2.0, 2.0))
    share = right.area / overlap.area
    assert _within(sum(right.covers(Point(x, y)) for x, y, _ in later) / 1000, share, 1000)


def test_target_in_an_overlap_without_area_lies_on_it() -> None:
    """Regions that only share an edge: the target is on that edge."""
    shared = box(0.0, 0.0, 1.0, 1.0).intersection(box(1.0, 0.0, 2.0, 1.0))
    rng = np.random.default_rng(4)
    for attempt in range(1, 50):
        x, y, _ = sample_target(shared, CURRENT, 0.0, attempt, rng)
        assert x == pytest.approx(1.0) and 0.0 <= y <= 1.0
