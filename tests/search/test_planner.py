"""The whole hierarchy on small worlds: statuses with meaning, verified plans, determinism."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from click.testing import CliRunner

from tests.scenes import BOX, SQUARE
from vimiqp.cli.main import cli
from vimiqp.scenario import Environment, Fingers, ObjectShape, Pose, Scenario
from vimiqp.search.forward import plan
from vimiqp.verify import verify_plan


def _slide(mass: float = 0.1, time_limit: float = 60.0, max_samples: int = 20) -> Scenario:
    """A 0.2 m square pushed 0.15 m to the right along the floor of a box."""
    base = Scenario(name="slide", plane="sagittal", object=ObjectShape(SQUARE, mass),
                    environment=BOX, start=Pose(0.0, 0.1, 0.0),
                    goal=Pose(0.15, 0.1, 0.0))
    opts = base.planner.with_overrides(time_limit=time_limit, max_samples=max_samples)
    return dataclasses.replace(base, planner=opts)


@pytest.fixture(scope="module")
def slide_plan():
    scenario = _slide()
    return scenario, plan(scenario, scenario.planner, np.random.default_rng(0))


@pytest.mark.slow
def test_slide_is_solved_and_passes_independent_verification(slide_plan) -> None:
    scenario, result = slide_plan
    assert result.status == "solved", result.message
    assert result.steps[0].pose == pytest.approx(scenario.start.as_tuple())
    assert result.steps[-1].pose == pytest.approx(scenario.goal.as_tuple())
    verification = verify_plan(result, scenario)
    assert verification.passed, [c for c in verification.checks if not c.passed]


@pytest.mark.slow
def test_slide_is_pushed_from_the_left(slide_plan) -> None:
    """Moving right against floor friction needs a finger force pointing right."""
    _, result = slide_plan
    pushes = [f.force[0] for s in result.steps for f in s.fingers if f.facet is not None]
    assert max(pushes) > 0.0


@pytest.mark.slow
def test_same_seed_same_plan(slide_plan) -> None:
    scenario, first = slide_plan
    again = plan(scenario, scenario.planner, np.random.default_rng(0))
    assert [s.pose for s in again.steps] == [s.pose for s in first.steps]


def test_gap_too_narrow_at_every_angle_is_no_path() -> None:
    """Two rooms joined by a 0.1 m high tunnel: a 0.2 m square cannot pass at any angle."""
    boundary = ((-1.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.05, 1.0), (0.05, 0.1), (-0.05, 0.1),
                (-0.05, 1.0), (-1.0, 1.0))
    wall = dataclasses.replace(_slide(), environment=Environment(boundary),
                               start=Pose(-0.5, 0.1, 0.0), goal=Pose(0.5, 0.1, 0.0))
    result = plan(wall, wall.planner, np.random.default_rng(0))
    assert result.status == "no_path"
    assert "slice" in result.message and not result.steps


@pytest.mark.slow
def test_too_heavy_for_the_fingers_is_exhausted() -> None:
    """Two fingers of 10 N cannot push a 50 kg block against floor friction (49 N); the
    search rejects every motion, but proves nothing (the block rests on the floor). The
    quasi-static screen (issue #17) rejects them before any contact call; without it the
    contact optimisation does."""
    heavy = dataclasses.replace(_slide(mass=50.0, time_limit=60.0, max_samples=2),
                                fingers=Fingers(2, 10.0))
    result = plan(heavy, heavy.planner, np.random.default_rng(0))
    assert result.status == "exhausted"
    search = result.stats.search
    assert search is not None and "quasi-static screen" in search.rejections
    assert search.cto_calls == 0
    unscreened = plan(heavy, heavy.planner.with_overrides(screen_knots=False),
                      np.random.default_rng(0))
    assert unscreened.status == "exhausted" and unscreened.stats.search is not None
    assert "contact optimisation infeasible" in unscreened.stats.search.rejections


@pytest.mark.slow
def test_cli_plan_writes_a_plan_and_exit_status(tmp_path, slide_plan) -> None:
    scenario_file = tmp_path / "slide.yaml"
    scenario_file.write_text(
        "name: slide\nplane: sagittal\nobject:\n  vertices: [[-0.1,-0.1],[0.1,-0.1],[0.1,0.1],"
        "[-0.1,0.1]]\nenvironment:\n  boundary: [[-1,0],[1,0],[1,1],[-1,1]]\n"
        "start: [0, 0.1, 0]\ngoal: [0.15, 0.1, 0]\n")
    result = CliRunner().invoke(cli, ["plan", str(scenario_file), "--out", str(tmp_path),
                                      "--no-render", "-q"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "slide" / "plan.json").exists()
    assert "solved" in result.output
