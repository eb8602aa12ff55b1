"""Sweeps (issue 19): ``--set`` and ``--seeds`` make one checked variant per run, each with its
folder, values and identity; a bad value stops the batch before anything is planned; the
summary groups the runs by every swept key; shipped files land whole.

Nothing here plans (the engines and resume are tests/runs/test_sweep_engines.py).
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import pytest
from click.testing import CliRunner

from tests.scenes import square_in_box
from tests.synthetic_plans import block_resting_on_floor
from vimiqp.cli.main import cli
from vimiqp.planfile import PlanStats, write_plan
from vimiqp.runs.batch import BatchJob, BatchRow, job_inputs
from vimiqp.runs.summary import group_rows, write_sweep_summary
from vimiqp.runs.sweep import (
    SweepError,
    make_sweep,
    parse_seeds,
    parse_set,
    run_key,
    run_label,
    sweep_jobs,
)
from vimiqp.runs.transfer import RUN_KEY, Shipment, finished_row


def _scene(tmp_path: Path, name: str = "move") -> str:
    path = tmp_path / f"{name}.yaml"
    path.write_text(square_in_box(name, "[0.1, 0.1, 0]") + "planner:\n  time_limit: 30\n",
                    encoding="utf-8")
    return str(path)


def test_set_values_are_read_as_yaml_like_a_scenario_file() -> None:
    assert parse_set("friction.finger=0.1,0.2,1e-3") == ("friction.finger", (0.1, 0.2, 1e-3))
    assert parse_set("goal=[0.1, 0.1, 0],[0, 0.2, 90]") == (
        "goal", ([0.1, 0.1, 0], [0, 0.2, 90]))
    assert parse_set("name=a,b") == ("name", ("a", "b"))
    assert parse_seeds("0-3,7") == (0, 1, 2, 3, 7)


@pytest.mark.parametrize(("option", "text", "expected"), [
    ("set", "friction.finger", "expected KEY=V1,V2"),
    ("set", "friction..finger=1", "expected KEY=V1,V2"),
    ("set", "friction.finger=", "expected one or more values"),
    ("set", "friction.finger=[0.1", "expected one or more values"),
    ("set", "object.mass=0.1,0.1", "the value 0.1 is given twice"),
    ("set", "planner.seed=1,2", "sweep seeds with --seeds"),
    ("seeds", "3-1", "--seeds: expected"),
    ("seeds", "0,0", "--seeds: expected"),
    ("seeds", "a", "--seeds: expected"),
    ("seeds", "4294967296", "--seeds: expected"),
])
def test_a_bad_option_is_one_clear_error(option: str, text: str, expected: str) -> None:
    with pytest.raises(SweepError) as info:
        make_sweep([text], None) if option == "set" else make_sweep([], text)
    message = str(info.value)
    assert expected in message and message.startswith(f"--{option}") and "\n" not in message


def test_a_key_given_twice_is_refused() -> None:
    with pytest.raises(SweepError, match="--set object.mass: given twice"):
        make_sweep(["object.mass=0.1", "object.mass=0.2"], None)


def test_the_cross_product_has_one_checked_variant_per_run(tmp_path: Path) -> None:
    """2 masses x 2 goals x 2 seeds: 8 jobs, each with its scenario variant (the goal's
    degrees turned into radians by the scenario checks), its values, its own folder under
    OUT/NAME/ and its own identity."""
    file = _scene(tmp_path)
    sweep = make_sweep(["object.mass=0.1,3", "goal=[0.1,0.1,0],[0,0.2,90]"], "0-1")
    assert sweep.swept([file]) == ("object.mass", "goal", "seed")
    jobs = sweep_jobs([file], sweep, BatchJob(file="", out=str(tmp_path / "out")))
    assert len(jobs) == 8
    assert [dict(j.values)["seed"] for j in jobs[:2]] == [0, 1]  # seeds vary fastest
    last = jobs[-1]
    assert last.values == (("object.mass", 3), ("goal", [0, 0.2, 90]), ("seed", 1))
    assert last.scenario is not None and last.scenario.object.mass == 3.0
    assert last.scenario.goal.as_tuple() == (0.0, 0.2, pytest.approx(math.pi / 2))
    assert last.folder("move") == tmp_path / "out" / "move" / "object.mass=3_goal=0,0.2,90_seed=1"
    assert job_inputs(last, last.scenario)[1].seed == 1
    assert len({j.folder(j.name) for j in jobs}) == 8
    assert len({j.run_key for j in jobs}) == 8
    again = sweep_jobs([file], sweep, BatchJob(file="", out=str(tmp_path / "out")))
    assert [j.run_key for j in again] == [j.run_key for j in jobs]  # nothing random in it


def test_without_set_or_seeds_each_scenario_keeps_its_folder(tmp_path: Path) -> None:
    file = _scene(tmp_path)
    (job,) = sweep_jobs([file], make_sweep([], None), BatchJob(file="", out="runs"))
    assert job.values == () and job.folder(job.name) == Path("runs/move")


@pytest.mark.parametrize(("option", "expected"), [
    ("friction.finger=0.1,abc", "--set friction.finger: expected a finite number (got 'abc')"),
    ("friction.finger=5", "--set friction.finger: expected a number in [0, 2] (got 5)"),
    ("friction.fingr=0.1", "--set friction.fingr: unknown key (did you mean 'finger'?)"),
    ("frction.finger=0.1", "--set frction.finger: unknown key (did you mean 'friction'?)"),
    ("object.vertices.x=1", "--set object.vertices.x: object.vertices is not a block"),
    ("planner.max_samples=0", "--set planner.max_samples: expected a whole number at least 1"),
    ("goal=[0.1, 0.1]", "--set goal: expected [x, y, theta]"),
])
def test_a_bad_value_names_the_file_the_key_what_and_what_was_found(
        tmp_path: Path, option: str, expected: str) -> None:
    file = _scene(tmp_path)
    with pytest.raises(SweepError) as info:
        sweep_jobs([file], make_sweep([option], None), BatchJob(file=""))
    assert str(info.value).startswith(f"{file}: {expected}"), str(info.value)


def test_a_variant_that_breaks_another_key_names_it_and_the_values(tmp_path: Path) -> None:
    """A square twice as big penetrates the floor at the file's start pose."""
    file = _scene(tmp_path)
    big = "object.vertices=[[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]"
    with pytest.raises(SweepError) as info:
        sweep_jobs([file], make_sweep([big], None), BatchJob(file=""))
    message = str(info.value)
    assert message.startswith(f"{file}: start: the object at this pose penetrates")
    assert "(with --set object.vertices=" in message


def test_bad_set_on_the_command_line_exits_2_and_plans_nothing(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["batch", _scene(tmp_path), "--set", "friction.finger=abc",
                                      "--out", str(out), "-q"])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and "--set friction.finger: expected a finite number" in lines[0]
    assert "Traceback" not in result.output
    assert not (out / "summary.json").exists() and not (out / "move").exists()


@pytest.mark.parametrize("args", [["--seed", "1", "--seeds", "0-1"],
                                  ["--scheduler", "nowhere"],
                                  ["--scheduler", "tcp://127.0.0.1:1", "--jobs", "2"]])
def test_conflicting_engine_options_exit_2(tmp_path: Path, args: list[str]) -> None:
    result = CliRunner().invoke(cli, ["batch", _scene(tmp_path), *args, "--out",
                                      str(tmp_path / "out"), "-q"])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output


def test_run_key_counts_what_is_planned_and_nothing_else(tmp_path: Path) -> None:
    (job,) = sweep_jobs([_scene(tmp_path)], make_sweep([], None), BatchJob(file=""))
    assert job.scenario is not None
    scenario, options = job_inputs(job, job.scenario)
    key = run_key(scenario, options)
    assert key == job.run_key and key.startswith("sha256:")
    moved = dataclasses.replace(scenario, source="elsewhere.yaml", description="notes")
    assert run_key(moved, options) == key
    for changed in (options.with_overrides(seed=1), options.with_overrides(time_limit=31)):
        assert run_key(scenario, changed) != key
    heavier = dataclasses.replace(scenario, object=dataclasses.replace(scenario.object,
                                                                       mass=0.2))
    assert run_key(heavier, options) != key


def test_labels_are_plain_folder_names() -> None:
    assert run_label((("friction.finger", 0.1), ("seed", 3))) == "friction.finger=0.1_seed=3"
    odd = run_label((("name", "a/b"),))
    assert odd.startswith("run-") and "/" not in odd
    assert run_label((("object.vertices", [[0, 0], [1, 0], [0, 1]]),)).startswith("run-")


def _row(values: tuple[tuple[str, object], ...], status: str = "solved",
         time_s: float = 1.0, verified: bool = True) -> BatchRow:
    return BatchRow("move", "move.yaml", status, time_s=time_s, verified=verified,
                    values=values)


def test_groups_count_successes_and_median_times_per_swept_value(tmp_path: Path) -> None:
    rows = [_row((("mu", 0.1), ("seed", 0)), time_s=1.0),
            _row((("mu", 0.1), ("seed", 1)), time_s=3.0),
            _row((("mu", 0.5), ("seed", 0)), status="timeout", time_s=30.0),
            _row((("mu", 0.5), ("seed", 1)), time_s=2.0, verified=False),
            BatchRow("other", "other.yaml", "bad_input")]
    groups = {(g.key, g.value): g for g in group_rows(rows, ["mu", "seed"])}
    assert list(groups) == [("mu", 0.1), ("mu", 0.5), ("seed", 0), ("seed", 1)]
    assert (groups["mu", 0.1].runs, groups["mu", 0.1].solved) == (2, 2)
    assert groups["mu", 0.1].median_time_s == 2.0 and groups["mu", 0.1].success_rate == 1.0
    assert groups["mu", 0.5].solved == 0 and groups["mu", 0.5].median_time_s is None
    assert groups["seed", 1].success_rate == 0.5 and groups["seed", 1].median_time_s == 3.0
    json_path, csv_path, groups_path = write_sweep_summary(rows, tmp_path, {}, ["mu", "seed"])
    header = csv_path.read_text().splitlines()[0].split(",")
    assert header[:4] == ["scenario", "mu", "seed", "file"]
    assert groups_path.read_text().splitlines()[1] == "mu,0.1,2,2,1.0,2.0"
    summary = json.loads(json_path.read_text())
    assert summary["swept"] == ["mu", "seed"] and summary["rows"][0]["values"] == {
        "mu": 0.1, "seed": 0}


def test_a_shipment_lands_whole_with_the_plan_last(tmp_path: Path) -> None:
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "plan.json").write_text("stale")
    row = BatchRow("move", "move.yaml", "solved")
    shipment = Shipment(row, str(folder), (("plan.json", b"{}"), ("plan.png", b"png"),
                                           ("sub/more.txt", b"x")))
    assert shipment.deliver() == row
    written = sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file())
    assert written == ["plan.json", "plan.png", "sub/more.txt"]
    assert (folder / "plan.json").read_bytes() == b"{}"
    with pytest.raises(ValueError, match="stay in its folder"):
        Shipment(row, str(folder), (("../escape", b"x"),)).deliver()
    assert not (tmp_path / "escape").exists()


def test_resume_takes_only_a_finished_plan_of_the_same_run(tmp_path: Path) -> None:
    job = BatchJob(file="move.yaml", out=str(tmp_path), out_is_folder=True, render=False,
                   run_key="sha256:abc", values=(("seed", 0),))
    assert finished_row(job) is None  # nothing there yet
    plan = block_resting_on_floor()
    write_plan(dataclasses.replace(plan, stats=PlanStats(planning_time_s=1.5,
                                                         extra={RUN_KEY: "sha256:abc"})),
               tmp_path / "plan.json")
    row = finished_row(job)
    assert row is not None and row.resumed and row.status == "solved"
    assert row.time_s == 1.5 and row.values == (("seed", 0),) and row.steps == len(plan.steps)
    assert finished_row(dataclasses.replace(job, run_key="sha256:other")) is None
    assert finished_row(dataclasses.replace(job, render=True)) is None  # no pictures
    (tmp_path / "plan.json").write_text("{not json")
    assert finished_row(job) is None


def test_scheduler_without_dask_is_one_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from vimiqp.runs.dask_engine import EngineError, run_dask

    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails
    with pytest.raises(EngineError, match=r"pip install 'vimiqp\[dask\]'"):
        run_dask([BatchJob(file="a.yaml")], "local", 1)


@pytest.mark.slow  # about 1 s: importing distributed, then the connection times out
def test_an_unreachable_scheduler_is_one_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("distributed")
    from vimiqp.runs import dask_engine

    monkeypatch.setattr(dask_engine, "CONNECT_TIMEOUT_S", 0.5)
    with pytest.raises(dask_engine.EngineError) as info:
        dask_engine.run_dask([BatchJob(file="a.yaml")], "tcp://127.0.0.1:9", 1)
    assert str(info.value).startswith("--scheduler tcp://127.0.0.1:9: cannot connect")
