"""``vimiqp simulate``: exit 0 when the object ends within the tolerances, 1 when not, 2 on
bad input with one line and no traceback; simulation.json and simulation.gif; and
``plan --simulate`` / ``batch --simulate`` recording the simulation's figures."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from tests.scenes import square_in_box
from tests.simulate import plans as P
from vimiqp.cli.main import cli
from vimiqp.planfile import Plan, plan_to_dict, read_plan, write_plan


def _write(plan: Plan, folder: Path) -> Path:
    return write_plan(plan, folder / "plan.json")


def _run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(cli, ["simulate", *args])
    return result.exit_code, result.stdout, result.stderr


@pytest.mark.slow
def test_a_plan_that_ends_on_its_goal_exits_0(tmp_path: Path) -> None:
    code, out, _ = _run(str(_write(P.carried(), tmp_path)), "--no-render")
    assert code == 0, out
    assert "carried: pass" in out
    data = json.loads((tmp_path / "simulation.json").read_text())
    assert data["passed"] is True and len(data["knots"]) == 20
    knot = data["knots"][5]
    assert set(knot["fingers"][0]) >= {"planned_force", "simulated_force"}
    assert not (tmp_path / "simulation.gif").exists()


@pytest.mark.slow
def test_a_dropped_object_exits_1_and_says_so(tmp_path: Path) -> None:
    plan = P.forces_scaled(P.carried(), 0.5)
    code, out, err = _run(str(_write(plan, tmp_path)), "--no-render", "--json")
    assert code == 1
    summary = json.loads(out)
    assert summary["passed"] is False and summary["dropped"] is True
    assert "misses the goal" in err.strip().splitlines()[-1]


def test_the_force_limit_comes_from_the_scenario_then_the_plan(tmp_path: Path) -> None:
    """--scenario's fingers.max_force wins over the plan's key, which wins over 10 N; a
    scenario of another name is bad input."""
    import dataclasses

    plan_file = _write(dataclasses.replace(P.carried(steps=4, rise=0.01),
                                           finger_max_force=6.0), tmp_path)
    _, out, _ = _run(str(plan_file), "--no-render", "--json")
    assert json.loads(out)["max_force_n"] == 6.0
    scenario = tmp_path / "carried.yaml"
    scenario.write_text(square_in_box("carried") + "fingers:\n  max_force: 8\n",
                        encoding="utf-8")
    _, out, _ = _run(str(plan_file), "--no-render", "--json", "--scenario", str(scenario))
    assert json.loads(out)["max_force_source"] == "scenario"
    other = tmp_path / "other.yaml"
    other.write_text(square_in_box("other"), encoding="utf-8")
    code, _, err = _run(str(plan_file), "--no-render", "--scenario", str(other))
    assert code == 2 and "not the plan's scenario" in err


@pytest.mark.parametrize("case", ["not json", "no steps", "bad option", "unknown option",
                                  "bad facet"])
def test_bad_input_is_one_line_and_exit_2(tmp_path: Path, case: str) -> None:
    path = tmp_path / "plan.json"
    data = plan_to_dict(P.carried(steps=4))
    args: list[str] = []
    if case == "not json":
        path.write_text("{", encoding="utf-8")
    else:
        if case == "no steps":
            data |= {"steps": [], "status": "exhausted"}
        if case == "bad facet":
            data["steps"][1]["fingers"][0]["facet"] = 7
        path.write_text(json.dumps(data), encoding="utf-8")
        args = {"bad option": ["--set", "kp=-3"], "unknown option": ["--set", "gain=3"]
                }.get(case, [])
    code, _, err = _run(str(path), "--no-render", *args)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err


@pytest.mark.slow
def test_simulation_gif_is_drawn_beside_the_plan(tmp_path: Path) -> None:
    from PIL import Image

    plan_file = _write(P.carried(steps=8, rise=0.02), tmp_path)
    out = tmp_path / "out"
    code, _, _ = _run(str(plan_file), "--out", str(out))
    assert code == 0
    with Image.open(out / "simulation.gif") as gif:
        assert gif.n_frames > 5
    assert not list(out.glob(".*tmp*"))  # atomic: no temporary files left


@pytest.mark.slow
def test_plan_and_batch_simulate_record_the_figures(tmp_path: Path) -> None:
    """A square resting on the floor: `plan --simulate` writes stats.simulation and
    simulation.json; `batch --simulate` adds the sim_* columns to the summary."""
    scenario = tmp_path / "rest.yaml"
    scenario.write_text(square_in_box("rest") + "planner:\n  time_limit: 60\n", encoding="utf-8")
    result = CliRunner().invoke(cli, ["plan", str(scenario), "--out", str(tmp_path / "p"),
                                      "--no-render", "--simulate", "-q"])
    assert result.exit_code == 0, result.output
    assert "simulate: pass" in result.stdout
    plan = read_plan(tmp_path / "p" / "rest" / "plan.json")
    assert plan.stats.simulation is not None and plan.stats.simulation.passed
    assert plan.finger_max_force == 10.0
    assert (tmp_path / "p" / "rest" / "simulation.json").is_file()
    out = tmp_path / "b"
    result = CliRunner().invoke(cli, ["batch", str(scenario), "--out", str(out), "--jobs", "1",
                                      "--no-render", "--simulate", "-q"])
    assert result.exit_code == 0, result.output
    with open(out / "summary.csv", newline="", encoding="utf-8") as fh:
        row = next(csv.DictReader(fh))
    assert row["sim_passed"] == "True" and float(row["sim_final_error_m"]) <= 0.01
    assert json.loads((out / "summary.json").read_text())["rows"][0]["sim_passed"] is True
