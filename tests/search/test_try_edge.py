"""How the forward pass tries an edge (vimiqp.search.forward._try_edge): the motions of
EdgeTries in attempt order, the odd try of each pair after a rest of ``dwell_steps``
knots at the current pose (so the fingers can regrasp), a failed try leaving the
trajectory as it was. The contact level is replaced by a recorder that rejects every
motion, so every try is seen."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import Point, box

import vimiqp.search.forward as forward
from tests.scenes import square_scenario
from tests.search.conftest import SQUARE_REST, square_search
from vimiqp.geometry.polygons import to_world
from vimiqp.motion.proposals import EdgeTries
from vimiqp.roadmap import Region, Roadmap, RoadmapValues, Slice


@pytest.mark.slow
@pytest.mark.parametrize("dwell", [3, 1])
def test_odd_tries_rest_first_and_rejected_tries_leave_no_trace(monkeypatch, roadmap, dwell
                                                                ) -> None:
    search = square_search(roadmap, max_samples=6, dwell_steps=dwell)
    scenario, options, start = search.scenario, search.options, SQUARE_REST
    i = roadmap.start_region
    j = next(n for n in roadmap.neighbours[i]
             if roadmap.regions[n].slice_index != roadmap.regions[i].slice_index)
    seen: list[np.ndarray] = []

    def reject(search_: forward.Search, length: int, goal: bool) -> bool:
        seen.append(search_.trajectory.array()[length:].copy())
        return False

    monkeypatch.setattr(forward, "check_contacts", reject)
    assert not forward._try_edge(search, i, j, goal=False)
    assert len(search.trajectory) == 1 and search.samples_tried == 6

    # the same motions, from a generator in the same state
    tries = EdgeTries(forward.Edge(scenario, options, search.free, roadmap.regions[i],
                                   roadmap.regions[j], False), start, np.random.default_rng(0))
    expected = [(attempt, tries.motion(attempt)) for attempt in range(6)]
    made = [(attempt, m) for attempt, m in expected if m is not None]
    assert len(seen) == len(made) == 6 - search.failures["collision"]
    assert {attempt % 2 for attempt, _ in made} == {0, 1}  # both kinds of try were made
    for new, (attempt, motion) in zip(seen, made, strict=True):
        rest = dwell if attempt % 2 else 0
        assert np.allclose(new[:rest], start) and len(new) == rest + len(motion.poses)
        assert np.allclose(new[rest:], motion.poses)
        assert not np.allclose(new[rest], start)  # the motion itself starts moving


def test_a_pivot_that_ends_in_a_sibling_region_moves_the_search_there(monkeypatch) -> None:
    """A hand-made roadmap: the square's slice at 0 (region 0) and the slice at 45
    degrees cut at y = 0.2 into HIGH (1, the goal's region, so the edge to it comes first)
    and LOW (2, along the floor). The edge 0 -> 1 is tried with LOW as a sibling. The
    (stubbed) contact level passes only motions that end with the square on the floor:
    the straight line into HIGH, tried first, ends in the air and is rejected; the pivot
    about the vertex it rests on ends in LOW: the new frame is region 2, which covers the
    last pose, and the edge to it counts as tried."""
    scenario = square_scenario()
    turn, half = math.pi / 4, 0.1 * math.sqrt(2)
    boxes = [(0.0, box(-0.9, 0.1, 0.9, 0.9)), (turn, box(-1 + half, 0.2, 1 - half, 1 - half)),
             (turn, box(-1 + half, half, 1 - half, 0.2))]
    regions = tuple(Region(k, 0 if theta == 0 else 1, theta, polygon,
                           (polygon.centroid.x, polygon.centroid.y))
                    for k, (theta, polygon) in enumerate(boxes))
    slices = (Slice(0, 0.0, regions[0].polygon, (0,)),
              Slice(1, turn, regions[1].polygon.union(regions[2].polygon), (1, 2)))
    roadmap = Roadmap(slices, regions, ((0, 1), (0, 2), (1, 2)), ((1, 2), (0, 2), (0, 1)),
                      start_region=0, goal_region=1, rotation_scale=0.1)
    values = RoadmapValues(np.array([1.0, 0.0, 0.5]), 2, True, "")
    search = square_search(roadmap, values, pivot_first=True, land_samples=False)
    shape = np.asarray(scenario.object.vertices, dtype=float)
    seen: list[int] = []

    def on_the_floor(search_: forward.Search, length: int, goal: bool) -> bool:
        seen.append(len(search_.trajectory) - length)
        return bool(to_world(shape, tuple(search_.trajectory.poses[-1]))[:, 1].min() < 1e-6)

    monkeypatch.setattr(forward, "check_contacts", on_the_floor)
    stack = [forward.Frame(0, 1)]
    frame = forward._expand(search, stack)
    assert frame is not None and frame.region == 2 and stack[0].tried == {1, 2}
    assert len(seen) == 3  # the straight pair rejected, then the pivot
    end = search.trajectory.poses[-1]
    assert regions[2].polygon.buffer(1e-6).covers(Point(end[0], end[1]))
    assert end[2] == pytest.approx(turn)


@pytest.mark.slow
@pytest.mark.parametrize("limit", [0, 2])
def test_an_edge_is_given_up_after_edge_rejections_rejected_motions(monkeypatch, roadmap,
                                                                    limit) -> None:
    """With ``edge_rejections`` 2 the edge ends at its second motion the contact level
    rejects (collisions do not count), the trajectory as before it and the edge counted as
    given up; with 0 (no limit) every one of the ``max_samples`` tries is made."""
    search = square_search(roadmap, max_samples=8, edge_rejections=limit)
    i = roadmap.start_region
    j = next(n for n in roadmap.neighbours[i]
             if roadmap.regions[n].slice_index != roadmap.regions[i].slice_index)
    calls: list[int] = []

    def reject(search_: forward.Search, length: int, goal: bool) -> bool:
        calls.append(length)
        return False

    monkeypatch.setattr(forward, "check_contacts", reject)
    assert forward._try_edge(search, i, j, goal=False) is None
    assert len(search.trajectory) == 1
    if limit:
        assert len(calls) == 2 and search.edges_given_up == 1
        assert search.samples_tried == 2 + search.failures["collision"]
    else:
        assert search.samples_tried == 8 and search.edges_given_up == 0
        assert len(calls) == 8 - search.failures["collision"]
