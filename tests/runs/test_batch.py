"""vimiqp batch: every file gets a row whatever happens to it, and the summary is written.

The scenarios are tiny (a square that only has to stay on the floor, planned in well under a
second), so what these tests measure is the batch machinery: worker processes, bad files,
crashing workers, exit statuses and the summary files.
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import pytest
from click.testing import CliRunner

from tests.scenes import square_in_box
from vimiqp.cli.main import cli
from vimiqp.runs.batch import BatchJob, BatchRow, exit_status, plan_job, run_batch
from vimiqp.runs.summary import write_summary


def _rest(name: str) -> str:
    return square_in_box(name) + "planner:\n  time_limit: 30\n"


BROKEN = _rest("broken").replace("environment:", "enviroment:")


def _write(folder: Path, name: str, text: str) -> str:
    path = folder / f"{name}.yaml"
    path.write_text(text, encoding="utf-8")
    return str(path)


def crash_on_request(job: BatchJob, events: object) -> BatchRow:
    """A worker function for the tests: dies hard for a file called crash.yaml (as a
    segfault or an out-of-memory kill would), else plans as the real worker does."""
    if Path(job.file).stem == "crash":
        os._exit(3)
    return plan_job(job, events)


@pytest.mark.slow
def test_broken_file_does_not_stop_the_batch(tmp_path: Path) -> None:
    """A square resting on the floor is solved and verified beside a file with a typo
    and a second file of the same name (it would overwrite OUT/rest/); the summary names
    the bad key; exit 1 because not everything was solved."""
    files = [_write(tmp_path, "rest", _rest("rest")),
             _write(tmp_path, "broken", BROKEN),
             _write(tmp_path, "again", _rest("rest"))]
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["batch", *files, "--jobs", "2", "--out", str(out),
                                      "--no-render"])
    assert result.exit_code == 1, result.output
    summary = json.loads((out / "summary.json").read_text())
    rest, broken, again = summary["rows"]  # in the order of the files given
    assert rest["status"] == "solved" and rest["verified"] is True
    assert broken["status"] == "bad_input" and "enviroment" in broken["message"]
    assert again["status"] == "bad_input" and "also the name of" in again["message"]
    plan = json.loads((out / "rest" / "plan.json").read_text())
    assert plan["status"] == "solved" and plan["stats"]["verification"]["passed"]
    with open(out / "summary.csv", newline="", encoding="utf-8") as fh:
        table = list(csv.DictReader(fh))
    assert [r["status"] for r in table] == ["solved", "bad_input", "bad_input"]
    assert summary["counts"] == {"solved": 1, "bad_input": 2}
    assert "broken: bad_input: " in result.output
    assert not [p for p in out.rglob(".*")], "temporary files left behind"


@pytest.mark.slow
def test_crashed_worker_is_an_error_row_and_others_finish(tmp_path: Path) -> None:
    """A worker that dies takes its own scenario down, retried once alone; the pool's
    other jobs are re-run and solved."""
    files = [_write(tmp_path, "crash", _rest("crash")),
             _write(tmp_path, "rest", _rest("rest"))]
    jobs = [BatchJob(file=f, out=str(tmp_path / "out"), render=False) for f in files]
    rows = run_batch(jobs, 2, work=crash_on_request)
    assert [r.status for r in rows] == ["error", "solved"]
    assert "worker process died" in rows[0].message
    assert rows[1].verified is True


def test_missing_solver_is_an_error_row_naming_it(tmp_path: Path) -> None:
    path = _write(tmp_path, "move", _rest("move").replace(
        "goal: [0, 0.1, 0]", "goal: [0.2, 0.1, 0]"))
    row = plan_job(BatchJob(file=path, out=str(tmp_path), solver="nosuchsolver",
                            render=False))
    assert row.status == "error"
    assert "nosuchsolver" in row.message and "install" in row.message


def test_no_readable_file_exits_2_with_a_summary(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["batch", str(tmp_path / "missing.yaml"),
                                      _write(tmp_path, "broken", BROKEN), "--out", str(out)])
    assert result.exit_code == 2, result.output
    rows = json.loads((out / "summary.json").read_text())["rows"]
    assert [r["status"] for r in rows] == ["bad_input", "bad_input"]
    assert "cannot be read" in rows[0]["message"]


def test_exit_status_rules() -> None:
    solved = BatchRow("a", "a.yaml", "solved", verified=True)
    unverified = BatchRow("b", "b.yaml", "solved", verified=False)
    timeout = BatchRow("c", "c.yaml", "timeout", verified=True)
    bad = BatchRow("d", "d.yaml", "bad_input")
    assert exit_status([solved, solved]) == 0
    assert exit_status([solved, unverified]) == 1
    assert exit_status([solved, timeout]) == 1
    assert exit_status([solved, bad]) == 1
    assert exit_status([bad, bad]) == 2


def test_summary_csv_round_trips_messages_with_commas(tmp_path: Path) -> None:
    rows = [BatchRow("a", "a.yaml", "timeout", time_s=3.2, steps=0, cto_calls=7,
                     message='tried 3 edges, 5 motions (rejected by "collision": 2)')]
    json_path, csv_path = write_summary(rows, tmp_path, {"jobs": 1})
    with open(csv_path, newline="", encoding="utf-8") as fh:
        (back,) = list(csv.DictReader(fh))
    assert back["message"] == rows[0].message and float(back["time_s"]) == 3.2
    assert back["gap"] == "" and back["cto_calls"] == "7"
    assert json.loads(json_path.read_text())["rows"][0]["status"] == "timeout"


def test_summary_table_shows_whole_names_in_80_columns() -> None:
    from rich.console import Console

    from vimiqp.cli.batch import summary_table

    rows = [BatchRow("unpeg-traversal", "u.yaml", "solved", time_s=11.7, steps=31, cto_calls=10,
                     gap=2.2e-5, verified=True),
            BatchRow("block-pivot", "b.yaml", "timeout", time_s=31.3, cto_calls=14,
                     verified=True)]
    console = Console(width=80, record=True, color_system=None)
    console.print(summary_table(rows))
    text = console.export_text()
    assert "unpeg-traversal" in text and "2.2e-05" in text and "timeout" in text


def test_a_bench_job_is_planned_by_plan_job_with_its_goal_and_overrides(tmp_path: Path) -> None:
    """The benchmark's goal, option overrides and exact folder go through the job."""
    from vimiqp.planfile import read_plan
    from vimiqp.runs.batch import job_inputs
    from vimiqp.runs.bench import BenchJob
    from vimiqp.scenario.reader import load_scenario

    path = _write(tmp_path, "move", _rest("move").replace(
        "goal: [0, 0.1, 0]", "goal: [0.2, 0.1, 0]"))
    job = BenchJob(file=path, out=str(tmp_path / "run"), render=False, seed=0,
                   goal=(0.0, 0.1, 0.0), overrides=(("max_samples", 25),))
    scenario, options = job_inputs(job, load_scenario(path))
    assert scenario.goal.as_tuple() == (0.0, 0.1, 0.0) and options.max_samples == 25
    row = plan_job(job)
    assert row.status == "solved" and row.plan == str(tmp_path / "run" / "plan.json")
    plan = read_plan(row.plan)
    assert plan.goal == (0.0, 0.1, 0.0)
    stats = plan.stats
    assert stats.verification is not None and stats.verification.passed
    assert stats.search is not None and stats.search.cto_calls == row.cto_calls
    bad = plan_job(BenchJob(file=path, out=str(tmp_path / "bad"), render=False,
                            overrides=(("no_such_option", 1),)))
    assert bad.status == "error" and "no_such_option" in bad.message
