"""Backtracking into an edge's samples (vimiqp.search.reentry.resample): when every
successor of a region failed, the edge that reached it goes on with its next motion, if
the motion it accepted was a random sample (``planner.edge_resamples`` times at most).
The contact level is replaced by a stub that accepts only random samples, so the first
motion accepted on the square's first edge is a random one."""

from __future__ import annotations

import math

import numpy as np
import pytest

import vimiqp.search.forward as forward
import vimiqp.search.reentry as reentry
from tests.scenes import square_scenario
from tests.search.conftest import square_search
from vimiqp.geometry.collision import free_space
from vimiqp.motion.proposals import EdgeTries
from vimiqp.motion.sampling import sample_target
from vimiqp.roadmap import Roadmap


def _search(roadmap: Roadmap, resamples: int) -> forward.Search:
    # no arrival regrasps (tests/search/test_regrasp.py): the stub stores no contacts
    return square_search(roadmap, edge_resamples=resamples, edge_rejections=0,
                         arrival_regrasps=0)


def _accept_random_samples(monkeypatch, search: forward.Search) -> None:
    """The stub contact level: the try the search is on passes if it is a random sample."""
    runs: list[forward.EdgeRun] = []
    made = forward._edge_run

    def recorded(*args, **kwargs) -> forward.EdgeRun:
        runs.append(made(*args, **kwargs))
        return runs[-1]

    def random_only(search_: forward.Search, length: int, goal: bool) -> bool:
        run = runs[-1]
        return run.tries.kind(run.next_attempt - 1) == "random"

    monkeypatch.setattr(forward, "_edge_run", recorded)
    monkeypatch.setattr(forward, "check_contacts", random_only)


@pytest.mark.slow
def test_a_region_backtracked_out_of_is_reached_again_by_the_next_random_sample(
        monkeypatch, roadmap) -> None:
    """With 1 resample: the start region's first edge accepts a random motion; the region
    it reached is popped; the same edge (not dead, not counted as a new edge) goes on with
    its next try, which ends at another pose; popped again, the edge is dead on the path."""
    search = _search(roadmap, resamples=1)
    _accept_random_samples(monkeypatch, search)
    stack = [forward.Frame(roadmap.start_region, 1)]
    first = forward._expand(search, stack)
    assert first is not None and first.via is not None
    j, run = first.via
    assert run.tries.kind(run.next_attempt - 1) == "random"
    end = search.trajectory.poses[-1].copy()
    stack.append(first)

    forward._backtrack(search, stack)  # every successor of ``first`` failed
    path = (roadmap.start_region,)
    assert len(search.trajectory) == 1 and (path, j) not in search.dead
    assert stack[0].resume == {j: run} and j not in stack[0].tried
    assert search.edges_resampled == 1 and search.edges_tried == 1
    accepted = run.next_attempt

    again = forward._expand(search, stack)
    assert again is not None and again.via is not None and again.via[1] is run
    assert again.via[0] == j and run.next_attempt > accepted and search.edges_tried == 1
    x, y, _ = search.trajectory.poses[-1]
    # another motion, ending at least RESAMPLE_SPACING of the radius from the first one
    # (less what settling onto a surface may move either end)
    spacing = reentry.RESAMPLE_SPACING * search.scenario.object.radius
    assert math.hypot(x - end[0], y - end[1]) >= spacing - 2 * search.options.contact_snap
    assert run.given_up == [tuple(end)]
    stack.append(again)

    forward._backtrack(search, stack)  # the one resample is spent: the edge is dead
    assert (path, again.region) in search.dead and not stack[0].resume
    assert search.edges_resampled == 1


@pytest.mark.slow
def test_with_no_resamples_the_region_is_dead_on_the_path(monkeypatch, roadmap) -> None:
    search = _search(roadmap, resamples=0)
    _accept_random_samples(monkeypatch, search)
    stack = [forward.Frame(roadmap.start_region, 1)]
    first = forward._expand(search, stack)
    assert first is not None
    stack.append(first)
    forward._backtrack(search, stack)
    assert ((roadmap.start_region,), first.region) in search.dead
    assert not stack[0].resume and search.edges_resampled == 0


def test_a_deterministic_motion_is_not_resampled(monkeypatch, roadmap) -> None:
    """Its next try is the same motion after a rest, ending at the same pose: the region it
    reached is dead on the path, whatever ``edge_resamples`` allows."""
    search = _search(roadmap, resamples=5)
    monkeypatch.setattr(forward, "check_contacts", lambda *args: True)  # the first try passes
    stack = [forward.Frame(roadmap.start_region, 1)]
    first = forward._expand(search, stack)
    assert first is not None and first.via is not None
    run = first.via[1]
    assert run.tries.kind(run.next_attempt - 1) != "random"
    stack.append(first)
    forward._backtrack(search, stack)
    assert ((roadmap.start_region,), first.region) in search.dead
    assert search.edges_resampled == 0


def test_the_subtree_of_a_resampled_region_is_forgotten(monkeypatch, roadmap) -> None:
    """Edges dead from the pose that is given up are dead no more: the region is reached
    again from another pose. Edges dead elsewhere stay dead."""
    search = _search(roadmap, resamples=1)
    _accept_random_samples(monkeypatch, search)
    stack = [forward.Frame(roadmap.start_region, 1)]
    first = forward._expand(search, stack)
    assert first is not None
    below = (roadmap.start_region, first.region)
    elsewhere = ((roadmap.start_region, -1), 7)
    search.dead |= {(below, 3), ((*below, 3), 4), elsewhere}
    stack.append(first)
    forward._backtrack(search, stack)
    assert search.dead == {elsewhere}


def test_random_targets_keep_away_from_the_ends_given_up(roadmap) -> None:
    """After ``avoid``, every random target of the edge lies outside the discs about the
    ends given up; once the discs cover the whole overlap, no target is left."""
    scenario = square_scenario()
    i = roadmap.start_region
    j = next(n for n in roadmap.neighbours[i]
             if roadmap.regions[n].slice_index != roadmap.regions[i].slice_index)
    here, there = roadmap.regions[i], roadmap.regions[j]
    edge = forward.Edge(scenario, scenario.planner, free_space(scenario.environment), here,
                        there, False)
    overlap = here.polygon.intersection(there.polygon)
    centre = overlap.representative_point()
    tries = EdgeTries(edge, (0.0, 0.1, 0.0), np.random.default_rng(0))
    spacing = 0.25 * math.sqrt(overlap.area)
    tries.avoid([(centre.x, centre.y, there.theta)], spacing)
    assert tries.targets_left()
    area = tries.edge.target_area
    assert area.area == pytest.approx(overlap.difference(centre.buffer(spacing)).area)
    for _ in range(20):
        x, y, _ = sample_target(area, (0.0, 0.1, 0.0), there.theta, 1, tries.rng)
        assert math.hypot(x - centre.x, y - centre.y) >= spacing - 1e-9
    far = math.hypot(*np.subtract(overlap.bounds[2:], overlap.bounds[:2]))  # its diagonal
    tries.avoid([(centre.x, centre.y, there.theta)], far)
    assert not tries.targets_left()


def test_with_resample_deterministic_the_edge_goes_on_with_its_next_kind(
        monkeypatch, roadmap) -> None:
    """``resample_deterministic``: the edge whose first (deterministic) try was accepted
    goes on, once the region it reached is popped, with the first try of another kind:
    not with the same motion after a rest, which ends at the same pose."""
    search = _search(roadmap, resamples=1)
    search.options = search.options.with_overrides(resample_deterministic=True)
    monkeypatch.setattr(forward, "check_contacts", lambda *args: True)  # every try passes
    stack = [forward.Frame(roadmap.start_region, 1)]
    first = forward._expand(search, stack)
    assert first is not None and first.via is not None
    j, run = first.via
    accepted = run.next_attempt - 1
    kind = run.tries.kind(accepted)
    assert kind != "random"
    end = tuple(search.trajectory.poses[-1])
    stack.append(first)

    forward._backtrack(search, stack)
    assert stack[0].resume == {j: run} and search.edges_resampled == 1
    assert run.given_up == [end]
    assert run.next_attempt == run.tries.next_kind(accepted, [end], 0.0)
    assert run.tries.kind(run.next_attempt) != kind
    again = forward._expand(search, stack)
    assert again is not None and again.via is not None and again.via[1] is run
    assert run.tries.kind(run.next_attempt - 1) != kind


def test_the_next_kind_skips_a_motion_that_ends_where_one_was_given_up(roadmap) -> None:
    """``EdgeTries.next_kind``: after try 0, the first try of another kind (the pair's
    rested twin is the same motion); a kind whose motion ends within the spacing of an end
    given up is skipped too, down to the random tries."""
    scenario = square_scenario()
    i = roadmap.start_region
    j = next(n for n in roadmap.neighbours[i]
             if roadmap.regions[n].slice_index != roadmap.regions[i].slice_index)
    edge = forward.Edge(scenario, scenario.planner, free_space(scenario.environment),
                        roadmap.regions[i], roadmap.regions[j], False)
    tries = EdgeTries(edge, (0.0, 0.1, 0.0), np.random.default_rng(0))
    assert tries.kinds[:2] == ("straight", "pivot")
    pivot = tries.motion(2)
    assert pivot is not None
    assert tries.next_kind(0, [], 0.01) == 2
    assert tries.next_kind(1, [], 0.01) == 2
    assert tries.next_kind(0, [pivot.target], 0.01) == 2 * len(tries.kinds)  # random next
    assert tries.kind(tries.next_kind(0, [pivot.target], 0.01)) == "random"
