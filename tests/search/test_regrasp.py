"""Arrival regrasps (vimiqp.search.reentry.regrasp): when every successor of a region
failed, the motion that reached it is solved again with the grasp of its last step
forbidden, and the region is tried afresh from the new contacts; once per arrival
(``planner.arrival_regrasps``), and only for a region with at most ``REGRASP_HEIGHT``
levels searched below it.

The first tests replace the contact level by stubs (the first try of every edge passes;
the re-solve passes and is recorded); the last plans a generated suite task whose search
exhausts its motions without regrasps and solves with them.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import vimiqp.search.forward as forward
import vimiqp.search.reentry as reentry
import vimiqp.search.windows as windows
from tests.search.conftest import square_search
from vimiqp.contact import CtoResult
from vimiqp.options import PlannerOptions
from vimiqp.roadmap import Roadmap
from vimiqp.scenario.reader import load_scenario
from vimiqp.verify import verify_plan

GRASP = (0, None)  # the stubs' grasp at every step: finger 0 on facet 0, finger 1 off
PIVOT_TASK = Path(__file__).parents[2] / "scenarios/generated/pivot-corner-03-rectangle.yaml"


def _search(roadmap: Roadmap, regrasps: int) -> forward.Search:
    return square_search(roadmap, arrival_regrasps=regrasps, edge_resamples=0)


def _stub_contact_level(monkeypatch, search: forward.Search, resolves: bool = True
                        ) -> list[tuple[int, int, tuple]]:
    """Every first try passes; every re-solve passes if ``resolves`` (recorded)."""
    calls: list[tuple[int, int, tuple]] = []

    def regrasp(search_: forward.Search, start: int, end: int, forbidden: tuple) -> bool:
        calls.append((start, end, forbidden))
        return resolves

    monkeypatch.setattr(forward, "check_contacts", lambda *args: True)
    monkeypatch.setattr(reentry, "regrasp_arrival", regrasp)
    monkeypatch.setattr(search.trajectory, "grasp", lambda step: GRASP)
    return calls


def _arrive(search: forward.Search, roadmap: Roadmap) -> list[forward.Frame]:
    stack = [forward.Frame(roadmap.start_region, 1)]
    first = forward._expand(search, stack)
    assert first is not None and first.via is not None
    return [*stack, first]


def test_a_dead_end_arrives_again_with_another_grasp_once(monkeypatch, roadmap) -> None:
    search = _search(roadmap, regrasps=1)
    calls = _stub_contact_level(monkeypatch, search)
    stack = _arrive(search, roadmap)
    first = stack[-1]
    path = (roadmap.start_region,)
    below = (*path, first.region)
    search.dead |= {(below, 3), ((*below, 3), 4), ((roadmap.start_region, -1), 7)}

    forward._backtrack(search, stack)  # every successor of ``first`` failed
    assert calls == [(1, first.length, (GRASP,))]  # the motion of steps 1..length-1
    again = stack[-1]
    assert len(stack) == 2 and again is not first
    assert (again.region, again.length, again.via) == (first.region, first.length, first.via)
    assert again.given_up_grasps == (GRASP,) and not again.tried
    assert search.arrivals_regrasped == 1 and len(search.trajectory) == first.length
    assert search.dead == {((roadmap.start_region, -1), 7)}  # its subtree is forgotten

    forward._backtrack(search, stack)  # the one regrasp is spent: the region is dead
    assert len(stack) == 1 and (path, first.region) in search.dead
    assert len(calls) == 1 and len(search.trajectory) == 1


def test_no_other_grasp_leaves_the_region_dead(monkeypatch, roadmap) -> None:
    search = _search(roadmap, regrasps=1)
    calls = _stub_contact_level(monkeypatch, search, resolves=False)
    stack = _arrive(search, roadmap)
    region = stack[-1].region
    forward._backtrack(search, stack)
    assert len(calls) == 1 and len(stack) == 1 and search.arrivals_regrasped == 0
    assert ((roadmap.start_region,), region) in search.dead


def test_a_region_with_a_deep_subtree_is_not_regrasped(monkeypatch, roadmap) -> None:
    search = _search(roadmap, regrasps=1)
    calls = _stub_contact_level(monkeypatch, search)
    stack = _arrive(search, roadmap)
    stack[-1].height = reentry.REGRASP_HEIGHT + 1
    forward._backtrack(search, stack)
    assert not calls and len(stack) == 1
    assert stack[0].height == reentry.REGRASP_HEIGHT + 2  # the parent saw its depth


def test_without_regrasps_nothing_is_solved_again(monkeypatch, roadmap) -> None:
    search = _search(roadmap, regrasps=0)
    calls = _stub_contact_level(monkeypatch, search)
    forward._backtrack(search, _arrive(search, roadmap))
    assert not calls and search.arrivals_regrasped == 0


@pytest.mark.slow
def test_a_pivot_that_exhausts_its_motions_solves_with_another_arrival_grasp() -> None:
    """pivot-corner-03 without the boundary's exact torque: the goal's region cannot be
    left for the goal from the grasp its motion arrived with; without regrasps every
    motion is spent (``exhausted``, a work bound, not the clock). With one, the region
    before it arrives again with another grasp, and the plan solves and passes
    ``verify``. (With that torque exact, the default since session 25, the first
    arrival's grasp already goes on to the goal.)"""
    scenario = load_scenario(PIVOT_TASK)
    # never reached: both ends are work-bound
    limit = {"time_limit": 600.0, "exact_boundary_torque": False}
    without = forward.plan(scenario, scenario.planner.with_overrides(arrival_regrasps=0,
                                                                      **limit))
    assert without.status == "exhausted"
    assert without.stats.search is not None and without.stats.search.arrivals_regrasped == 0
    plan = forward.plan(scenario, scenario.planner.with_overrides(arrival_regrasps=1, **limit))
    assert plan.status == "solved" and verify_plan(plan).passed
    assert plan.stats.search is not None and plan.stats.search.arrivals_regrasped >= 1


@dataclass(frozen=True)
class _Problem:  # what the stubbed builder returns; the regrasp replaces its grasps
    forbidden_grasps: tuple = ()


@pytest.mark.parametrize(("forbidden", "reason"), [
    ((GRASP,), "arrival regrasp infeasible"), ((), "contact optimisation infeasible")])
def test_a_refused_regrasp_is_counted_apart_from_rejected_motions(
        monkeypatch, forbidden: tuple, reason: str) -> None:
    """A regrasp that finds no other grasp rejects no sampled motion (the motion keeps
    its grasp), so the plan's rejections name it apart (docs/plan-format.md)."""
    seen: list[tuple] = []

    def solve(problem: _Problem, *args: object) -> CtoResult:
        seen.append(problem.forbidden_grasps)
        return CtoResult("infeasible", None)

    monkeypatch.setattr(windows, "build_problem", lambda *a, **k: _Problem())
    monkeypatch.setattr(windows, "solve_cto", solve)
    trajectory = SimpleNamespace(array=lambda: np.zeros((12, 3)), boundary=lambda first: None)
    search = SimpleNamespace(options=PlannerOptions(), trajectory=trajectory, scenario=None,
                             remaining=lambda: 60.0, failures=Counter(), cto_calls=0,
                             cto_build=0.0, cto_solve=0.0, last_status="")
    assert not windows._solve_range(search, 4, 12, False, forbidden)  # type: ignore[arg-type]
    assert seen == [forbidden] and search.failures == Counter({reason: 1})
