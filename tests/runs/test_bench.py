"""vimiqp bench: the fits, summaries and tables on synthetic numbers, the intermediate
goals of the complexity analysis on the corridor, the machine record."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from tests.paths import SCENARIOS
from vimiqp.geometry.collision import free_space, pose_is_free
from vimiqp.options import PlannerOptions
from vimiqp.render.complexity import draw_complexity
from vimiqp.runs.bench import (
    PAPER_TIMES_S,
    BenchSettings,
    RunRecord,
    ablation_summary,
    complexity_summary,
    fit_line,
    goals_along,
    goals_with_arc,
    machine_info,
    main_jobs,
    random_order_option,
    roadmap_path_poses,
    se2_distance,
    summarise,
)
from vimiqp.runs.report import ablation_markdown, summary_markdown
from vimiqp.scenario.reader import load_scenario

CORRIDOR = SCENARIOS / "corridor.yaml"


def _run(status: str, time_s: float, seed: int = 0, variant: str = "default",
         scenario: str = "corridor", **kw: float) -> RunRecord:
    return RunRecord(scenario=scenario, variant=variant, seed=seed, status=status,
                     verified=status == "solved", planning_time_s=time_s, **kw)  # type: ignore[arg-type]


def test_fit_recovers_an_exact_line_and_scores_noise_lower() -> None:
    x = np.linspace(0.1, 1.5, 9)
    exact = fit_line(x, 3.0 * x + 2.0)
    assert exact is not None
    assert exact.slope == pytest.approx(3.0) and exact.intercept == pytest.approx(2.0)
    assert exact.r2 == pytest.approx(1.0)
    noisy = fit_line(x, 3.0 * x + np.random.default_rng(0).normal(0, 1.0, x.size))
    assert noisy is not None and noisy.r2 is not None and noisy.r2 < 0.99


def test_fit_of_a_constant_counter_is_flat_and_degenerate_inputs_give_none() -> None:
    flat = fit_line([0.2, 0.5, 0.9], [9, 9, 9])
    assert flat is not None and flat.slope == 0.0 and flat.intercept == 9 and flat.r2 is None
    assert fit_line([0.5], [1.0]) is None
    assert fit_line([0.5, 0.5], [1.0, 2.0]) is None


def test_summary_medians_range_success_and_ratio_against_the_paper() -> None:
    runs = [_run("solved", 7.2, 0, cto_build_time_s=0.72, cto_solve_time_s=3.6),
            _run("solved", 14.4, 1, cto_build_time_s=1.44, cto_solve_time_s=7.2),
            _run("timeout", 40.0, 2, cto_build_time_s=4.0, cto_solve_time_s=20.0)]
    s = summarise("corridor", runs)
    assert (s.runs, s.successes) == (3, 2)
    assert s.time_median_s == 14.4 and (s.time_min_s, s.time_max_s) == (7.2, 40.0)
    assert s.success_median_s == pytest.approx(10.8)  # the timeout is left out
    assert s.paper_s == PAPER_TIMES_S["corridor"] == 7.2
    assert s.ratio == pytest.approx(1.5)
    assert s.build_share == pytest.approx(0.1) and s.solve_share == pytest.approx(0.5)
    assert dict(s.statuses) == {"solved": 2, "timeout": 1}
    row = next(line for line in summary_markdown([s]).splitlines() if "corridor" in line)
    assert "| 2/3 |" in row and "1.5x" in row and "10.80" in row and "50%" in row


def test_no_success_means_no_ratio_and_an_unverified_plan_is_no_success() -> None:
    unverified = dataclasses.replace(_run("solved", 3.0), verified=False)
    s = summarise("peg-in-wall", [unverified, _run("timeout", 40.0, 1, scenario="peg-in-wall")])
    assert s.successes == 0 and s.ratio is None and s.success_median_s is None
    row = summary_markdown([s]).splitlines()[-1]
    assert "| 0/2 |" in row and "n/a" in row


def test_ablation_ratio_pairs_same_scenario_and_seed() -> None:
    records = [_run("solved", 10.0), _run("solved", 25.0, variant="whole-trajectory"),
               _run("solved", 4.0, scenario="peg"),
               _run("timeout", 40.0, scenario="peg", variant="whole-trajectory")]
    rows = {r["scenario"]: r for r in ablation_summary(records)["rows"]}
    assert rows["corridor"]["time_ratio"] == pytest.approx(2.5)
    assert rows["peg"]["time_ratio"] is None and not rows["peg"]["variant_success"]
    text = ablation_markdown(ablation_summary(records))
    assert "success 1/2 against 2/2" in text


def test_se2_distance_counts_rotation_as_arc_length_of_the_radius_of_gyration() -> None:
    rho = 0.25
    assert se2_distance((0, 0, 0), (0.3, 0.4, 0), rho) == pytest.approx(0.5)
    assert se2_distance((0, 0, 0), (0, 0, -math.pi / 2), rho) == pytest.approx(rho * math.pi / 2)


def test_corridor_goals_are_free_spread_and_end_at_the_goal() -> None:
    scenario = load_scenario(CORRIDOR)
    path = roadmap_path_poses(scenario)
    assert path[0] == scenario.start.as_tuple() and path[-1] == scenario.goal.as_tuple()
    goals = goals_along(scenario, path, 8)
    assert len(goals) == 8 and goals[-1] == pytest.approx(scenario.goal.as_tuple())
    free = free_space(scenario.environment)
    assert all(pose_is_free(free, scenario.object, g, 1e-6) for g in goals)
    # The corridor passes x = 0 lying down: the goals must cross it, not bunch at one end.
    xs = [g[0] for g in goals]
    assert min(xs) < -0.2 and max(xs) > 0.2 and len(set(goals)) == 8
    assert any(abs(abs(g[2]) - math.pi / 2) < 1e-9 for g in goals)  # lying in the gap


def test_goal_arc_lengths_grow_to_the_path_length_while_distance_from_start_need_not() -> None:
    # The corridor path turns to -90 degrees and back: its last goal (pure translation)
    # is nearer the start in SE(2) than goals lying in the gap, but farthest along the path.
    scenario = load_scenario(CORRIDOR)
    path = roadmap_path_poses(scenario)
    picked = goals_with_arc(scenario, path, 8)
    rho = scenario.object.radius_of_gyration
    total = sum(se2_distance(a, b, rho) for a, b in zip(path, path[1:], strict=False))
    arcs = [a for _, a in picked]
    assert arcs == sorted(arcs) and arcs[-1] == pytest.approx(total)
    start = scenario.start.as_tuple()
    direct = [se2_distance(start, g, rho) for g, _ in picked]
    assert all(d <= a + 1e-9 for d, a in zip(direct, arcs, strict=True))  # triangle inequality
    assert direct[-1] < max(direct)


def test_complexity_fits_only_solved_goals_and_judges_linearity() -> None:
    records = [dataclasses.replace(_run("solved", 2.0 * d, variant="complexity",
                                        nodes_explored=int(4 * d) + 1, cto_calls=int(10 * d),
                                        value_iterations=9), distance=d)
               for d in (0.2, 0.4, 0.6, 0.8, 1.0)]
    records.append(dataclasses.replace(_run("timeout", 40.0, variant="complexity",
                                            cto_calls=3), distance=1.2))
    c = complexity_summary(records, "synthetic")
    assert (c["goals"], c["successes"], c["fitted_on"]) == (6, 5, "successful goals")
    assert c["fits"]["cto_calls"]["slope"] == pytest.approx(10.0)
    assert c["fits"]["cto_calls"]["linear"] and not c["fits"]["value_iterations"]["linear"]
    assert [p["distance"] for p in c["points"]] == sorted(p["distance"] for p in c["points"])
    assert c["fits_along_path"] is None  # no path distances recorded


def test_complexity_along_the_path_is_fitted_on_its_own_axis() -> None:
    # Distance from the start rises then falls back (a turn away and back); the counter
    # grows with the distance along the path: linear there, not against the start distance.
    along = (0.3, 0.6, 0.9, 1.2, 1.5, 1.8)
    direct = (0.3, 0.6, 0.9, 0.8, 0.5, 0.4)
    records = [dataclasses.replace(_run("solved", 3.0, variant="complexity",
                                        cto_calls=int(round(10 * a))), distance=d,
                                   path_distance=a) for a, d in zip(along, direct, strict=True)]
    c = complexity_summary(records, "synthetic")
    assert c["fits_along_path"]["cto_calls"]["slope"] == pytest.approx(10.0)
    assert c["fits_along_path"]["cto_calls"]["linear"]
    assert not c["fits"]["cto_calls"]["linear"]


@pytest.mark.slow
def test_complexity_plot_is_a_png_with_four_panels_wide(tmp_path: Path) -> None:
    records = [dataclasses.replace(_run("solved", d, variant="complexity", cto_calls=3),
                                   distance=d) for d in (0.3, 0.6, 0.9)]
    c = complexity_summary(records, "synthetic") | {"scenario": "corridor"}
    path = draw_complexity(c, tmp_path / "complexity.png", dpi=50)
    header = path.read_bytes()[:24]
    assert header[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = int.from_bytes(header[16:20], "big"), int.from_bytes(header[20:24], "big")
    assert width > 3 * height  # four panels side by side, as written
    with_path = c | {"fits_along_path": c["fits"],
                     "points": [p | {"path_distance": p["distance"]} for p in c["points"]]}
    header = draw_complexity(with_path, tmp_path / "two.png", dpi=50).read_bytes()[:24]
    w2, h2 = int.from_bytes(header[16:20], "big"), int.from_bytes(header[20:24], "big")
    assert w2 == width and h2 > 1.8 * height  # a second row against the path distance


def test_machine_info_names_the_machine_and_solver_stack() -> None:
    info = machine_info()
    assert {"cores", "cpu", "python", "highs", "pyomo"} <= set(info)
    assert isinstance(info["cores"], int) and info["cores"] >= 1
    assert info["highs"][0].isdigit() and info["pyomo"][0].isdigit()


def test_jobs_cover_every_seed_and_the_ablations() -> None:
    settings = BenchSettings(files=("a.yaml", "b.yaml"), repeat=3)
    jobs = main_jobs(settings)
    default = [(Path(j.file).stem, j.seed) for j in jobs if j.variant == "default"]
    assert sorted(default) == [(f, s) for f in "ab" for s in range(3)]
    whole = [j for j in jobs if j.variant == "whole-trajectory"]
    assert len(whole) == 2 and all(j.incremental is False and j.seed == 0 for j in whole)
    assert len({j.out for j in jobs}) == len(jobs)  # no two runs share a plan folder
    has_option = "successor_order" in {f.name for f in dataclasses.fields(PlannerOptions)}
    assert (random_order_option() is not None) == has_option
