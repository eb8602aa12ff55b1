"""Each plan status says what was proven (issue #20): no_path and infeasible are proofs,
exhausted and timeout are not. Tiny worlds: a 0.2 m square in a 2 x 1 m box."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import pytest
from click.testing import CliRunner

from vimiqp.cli.main import cli
from vimiqp.planfile import read_plan
from vimiqp.scenario import Environment, Fingers, ObjectShape, Pose, Scenario
from vimiqp.search.forward import plan

SQUARE = ((-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1))
BOX = ((-1.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-1.0, 1.0))
WALL = ((-0.05, 0.0), (0.05, 0.0), (0.05, 1.0), (-0.05, 1.0))  # floor to ceiling
ON_FLOOR = Pose(0.0, 0.1, 0.0)
IN_BOX = Environment(BOX)


def _square(goal: Pose, mass: float = 0.1, start: Pose = ON_FLOOR,
            environment: Environment = IN_BOX, **planner: object) -> Scenario:
    base = Scenario(name="square", plane="sagittal", object=ObjectShape(SQUARE, mass),
                    environment=environment, start=start, goal=goal,
                    fingers=Fingers(count=2, max_force=10.0))
    options = base.planner.with_overrides(**{"time_limit": 60.0, **planner})
    return dataclasses.replace(base, planner=options)


def _tip(**planner: object) -> Scenario:
    """Tip the square over its right floor corner by 90 degrees (4 slices, 0..90 deg).
    The straight line turns it about its centre, into the floor; the pivot works."""
    return _square(Pose(0.2, 0.1, math.pi / 2), slices=4, slice_range=(0.0, math.pi / 2),
                   **planner)


def test_a_closed_wall_is_no_path() -> None:
    """A wall from floor to ceiling between start and goal: a proof at slice resolution."""
    scenario = _square(Pose(0.5, 0.1, 0.0), start=Pose(-0.5, 0.1, 0.0),
                       environment=Environment(BOX, obstacles=(WALL,)))
    result = plan(scenario)
    assert result.status == "no_path" and not result.steps
    assert "disjoint" in result.message


def test_too_heavy_to_hold_in_the_air_is_infeasible() -> None:
    """A 10 kg square resting in mid-air at the goal: two 10 N fingers give at most 20 N,
    less than its weight of 98.1 N. Proven before any roadmap or search."""
    result = plan(_square(Pose(0.0, 0.5, 0.0), mass=10.0))
    assert result.status == "infeasible" and not result.steps
    assert result.message.startswith("goal pose (0 m, 0.5 m, 0 deg) cannot be held at rest")
    assert "20 N < its weight 98.1 N" in result.message
    assert result.stats.search is None and result.stats.roadmap is None


def test_a_start_in_the_air_is_named() -> None:
    result = plan(_square(ON_FLOOR, mass=10.0, start=Pose(0.0, 0.5, 0.0)))
    assert result.status == "infeasible" and result.message.startswith("start pose")


def test_one_sample_per_edge_is_exhausted_not_infeasible() -> None:
    """The tip is solvable (next test); with one motion per edge only the straight line
    is tried, it collides, and the verdict says that nothing was proven."""
    result = plan(_tip(max_samples=1))
    assert result.status == "exhausted" and not result.steps
    msg = result.message
    assert "no proof" in msg and "motion level" in msg and "collision (1)" in msg
    assert "1 edges, 1 sampled motions" in msg and "0 contact calls" in msg
    assert "--max-samples" in msg and "--explore" in msg


@pytest.mark.slow
def test_the_tip_is_solved_with_the_default_budget() -> None:
    result = plan(_tip())
    assert result.status == "solved", result.message


def test_a_tiny_time_limit_is_timeout() -> None:
    result = plan(_square(Pose(0.15, 0.1, 0.0), time_limit=1e-3))
    assert result.status == "timeout" and "time limit" in result.message


def test_explore_doubles_the_samples_and_turns_on_every_proposal() -> None:
    options = _tip(max_samples=3).planner.explored()
    assert options.max_samples == 6 and options.every_proposal
    assert options.edge_rejections == 0  # every one of the 6 is tried


TIP_FILE = ("name: tip\nplane: sagittal\nobject:\n  vertices: [[-0.1,-0.1],[0.1,-0.1],[0.1,0.1],"
            "[-0.1,0.1]]\nenvironment:\n  boundary: [[-1,0],[1,0],[1,1],[-1,1]]\n"
            "start: [0, 0.1, 0]\ngoal: [0.2, 0.1, 90]\nplanner:\n  slices: 4\n"
            "  slice_range: [0, 90]\n")


@pytest.mark.parametrize("flags", [["--max-samples", "1"], ["--max-samples", "1", "--explore"]])
def test_cli_exhausted_exits_1_and_names_the_remedies(tmp_path: Path, flags: list[str]) -> None:
    """--explore doubles the 1 sample to 2: the straight line with and without a rest,
    both into the floor."""
    file = tmp_path / "tip.yaml"
    file.write_text(TIP_FILE)
    result = CliRunner().invoke(cli, ["plan", str(file), "--out", str(tmp_path),
                                      "--no-render", "-q", *flags])
    assert result.exit_code == 1, result.output
    written = json.loads((tmp_path / "tip" / "plan.json").read_text())
    assert written["status"] == "exhausted"
    assert written["stats"]["samples_tried"] == (2 if "--explore" in flags else 1)
    assert "--explore" in written["message"] and "exhausted" in result.stdout
    assert read_plan(tmp_path / "tip" / "plan.json").status == "exhausted"
    verified = CliRunner().invoke(cli, ["verify", str(tmp_path / "tip" / "plan.json")])
    assert verified.exit_code == 0  # consistent: an unsolved plan carries no steps


@pytest.mark.slow
def test_cli_batch_counts_exhausted_separately(tmp_path: Path) -> None:
    file = tmp_path / "tip.yaml"
    file.write_text(TIP_FILE)
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["batch", str(file), "--out", str(out), "--no-render",
                                      "-q", "-j", "1", "--max-samples", "1"])
    assert result.exit_code == 1, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["counts"]["exhausted"] == 1 and "infeasible" not in summary["counts"]
