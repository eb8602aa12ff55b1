"""The typed ``stats`` of a plan file: exact round trips through write/read, the key order
the planner has always written, and files from other tools or older versions (unknown or
partial stats) read and written back unchanged."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

from tests import synthetic_plans as sp
from vimiqp.planfile import (
    CheckStats,
    FinalCto,
    PlanStats,
    RoadmapStats,
    ScreenStats,
    SearchStats,
    VerificationStats,
    read_plan,
    stats_from_dict,
    stats_to_dict,
    write_plan,
)
from vimiqp.runs.batch import BatchJob
from vimiqp.runs.bench import BenchJob

FULL = PlanStats(
    planning_time_s=8.93,
    roadmap=RoadmapStats(nodes=14, edges=25, value_iterations=7, seed=3, time_s=0.0074),
    search=SearchStats(
        nodes_explored=4, cto_calls=24, cto_time_s=8.71, cto_build_time_s=1.2,
        cto_solve_time_s=7.51, motion_time_s=0.06, edges_tried=3, samples_tried=15,
        edges_given_up=1, edges_resampled=2, arrivals_regrasped=1,
        rejections={"collision": 6, "contact optimisation infeasible": 10}, incremental=True,
        final_cto=FinalCto(objective=295.1, lower_bound=207.6, gap=0.296,
                           torque_residual=6.7e-16, polished=True, steps=41, whole_plan=True,
                           start_objective=512.5, improved=True),
        windows_kept=9, windows_polished=8, worst_torque_residual=3.1e-15),
    verification=VerificationStats(passed=False, checks=(
        CheckStats("penetration", 2, 9.7e-5, 1e-3, True, "between steps 7 and 8 (s=0.50)"),
        CheckStats("torque balance", 5, None, 0.05, False, "step 1"))),
)
PLANNER_ORDER = [
    "roadmap_nodes", "roadmap_edges", "value_iterations", "seed", "roadmap_time_s",
    "planning_time_s", "nodes_explored", "cto_calls", "cto_time_s", "cto_build_time_s",
    "cto_solve_time_s", "motion_time_s", "edges_tried", "samples_tried", "edges_given_up",
    "edges_resampled", "arrivals_regrasped", "rejections", "incremental", "final_cto",
    "windows_kept", "windows_polished",
    "worst_torque_residual", "verification"]


def _written(stats: PlanStats, tmp_path: Path) -> dict[str, Any]:
    path = write_plan(dataclasses.replace(sp.block_carried(), stats=stats),
                      tmp_path / "plan.json")
    return dict(json.loads(path.read_text(encoding="utf-8"))["stats"])


def _file_with_stats(stats: dict[str, Any], tmp_path: Path) -> Path:
    path = write_plan(sp.block_carried(), tmp_path / "plan.json")
    data = json.loads(path.read_text(encoding="utf-8"))
    data["stats"] = stats
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def test_plan_stats_round_trip_through_write_and_read_exactly(tmp_path: Path) -> None:
    written = _written(FULL, tmp_path)
    assert read_plan(tmp_path / "plan.json").stats == FULL
    assert list(written) == PLANNER_ORDER
    assert written["final_cto"] == {"objective": 295.1, "lower_bound": 207.6, "gap": 0.296,
                                    "torque_residual": 6.7e-16, "polished": True, "steps": 41,
                                    "whole_plan": True, "start_objective": 512.5,
                                    "improved": True}
    assert written["verification"]["checks"][1]["value"] is None


def test_a_final_cost_written_before_the_whole_plan_keys_is_kept_as_it_was(
        tmp_path: Path) -> None:
    """Files from before issue #16's whole-plan cost lack its four keys: their search
    block is not given the new keys' defaults, it is written back exactly as read."""
    raw = stats_to_dict(FULL)
    raw["final_cto"] = {"objective": 1.5, "lower_bound": 1.4, "gap": 0.07,
                        "torque_residual": 1e-16, "polished": True}
    stats = read_plan(_file_with_stats(raw, tmp_path)).stats
    assert stats.search is None and stats.extra["final_cto"] == raw["final_cto"]
    assert _written(stats, tmp_path) == raw


def test_each_level_that_did_not_run_writes_no_keys(tmp_path: Path) -> None:
    no_path = PlanStats(planning_time_s=0.1, roadmap=FULL.roadmap)
    contacts_only = PlanStats(planning_time_s=0.2, search=SearchStats(final_cto=None))
    assert list(_written(no_path, tmp_path)) == PLANNER_ORDER[:6]
    assert read_plan(tmp_path / "plan.json").stats == no_path
    written = _written(contacts_only, tmp_path)
    assert list(written) == PLANNER_ORDER[5:-1] and written["final_cto"] is None
    assert read_plan(tmp_path / "plan.json").stats == contacts_only


def test_an_unknown_stats_key_is_read_and_written_back(tmp_path: Path) -> None:
    raw = stats_to_dict(FULL) | {"solver_version": "other-tool 2.1", "nested": {"a": [1, 2]}}
    stats = read_plan(_file_with_stats(raw, tmp_path)).stats
    assert stats.extra == {"solver_version": "other-tool 2.1", "nested": {"a": [1, 2]}}
    assert dataclasses.replace(stats, extra={}) == FULL
    assert _written(stats, tmp_path) == raw


def test_stats_that_fit_no_typed_record_are_kept_as_they_were(tmp_path: Path) -> None:
    """An older file: search counters without the build/solve split, a final cost without
    a residual, a verification of another shape, a string time."""
    search = stats_to_dict(PlanStats(search=FULL.search))
    del search["cto_build_time_s"]
    raw = search | {"planning_time_s": "fast", "verification": {"ok": True},
                    "final_cto": {"objective": 1.0, "lower_bound": 1.0, "gap": 0.0}}
    stats = read_plan(_file_with_stats(raw, tmp_path)).stats
    assert (stats.search, stats.planning_time_s, stats.verification) == (None, None, None)
    assert stats.extra == raw
    assert _written(stats, tmp_path) == raw


def test_values_of_the_wrong_type_never_become_typed_fields() -> None:
    raw = stats_to_dict(PlanStats(roadmap=RoadmapStats()))
    for key, value in (("seed", True), ("roadmap_nodes", 2.5), ("roadmap_time_s", None)):
        stats = stats_from_dict(raw | {key: value})
        assert stats.roadmap is None and stats.extra == raw | {key: value}
    assert stats_from_dict({}) == PlanStats()


def test_a_bench_job_plans_into_its_own_folder_a_batch_job_into_a_named_one() -> None:
    assert BatchJob(file="a.yaml", out="runs").folder("unpeg") == Path("runs/unpeg")
    assert BenchJob(file="a.yaml", out="runs/s0").folder("unpeg") == Path("runs/s0")


def test_the_screen_group_is_one_added_key_that_round_trips(tmp_path: Path) -> None:
    """stats.screen (issue #17) comes after the search keys; a file without it reads as
    before, and a malformed one is kept verbatim."""
    screened = dataclasses.replace(FULL, screen=ScreenStats(
        knots_screened=481, motions_screened_out=8, motions_retimed=2,
        retimed_motions_passed=1, screen_time_s=3.06))
    written = _written(screened, tmp_path)
    assert list(written) == [*PLANNER_ORDER[:-1], "screen", "verification"]
    assert read_plan(tmp_path / "plan.json").stats == screened
    odd = stats_to_dict(FULL) | {"screen": {"knots_screened": "many"}}
    stats = stats_from_dict(odd)
    assert stats.screen is None and stats.extra == {"screen": {"knots_screened": "many"}}
