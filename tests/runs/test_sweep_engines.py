"""Sweeps on both engines (issue 19): worker processes and a Dask LocalCluster give the same
runs; a killed sweep resumes without re-planning what it finished; a dying Dask worker
costs its own run only.

The scene is the 0.2 m square pushed 0.1 m along the floor or lifted 0.1 m (tests.scenes):
each plan takes well under a second, except that 3 kg cannot be held in the air (20 N of
fingers < 29.4 N), a proof the holding LP finds at once.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

from tests.commands import vimiqp_argv
from tests.scenes import square_in_box
from vimiqp.cli.main import cli
from vimiqp.runs.batch import BatchJob, BatchRow
from vimiqp.runs.sweep import make_sweep, sweep_jobs

SWEEP = ["--set", "object.mass=0.1,3", "--set", "goal=[0.1,0.1,0],[0,0.2,0]",
         "--seeds", "0-1"]
SAME = ("scenario", "status", "steps", "cto_calls", "objective", "gap", "verified", "values",
        "message")


def _scene(tmp_path: Path) -> str:
    path = tmp_path / "move.yaml"
    path.write_text(square_in_box("move", "[0.1, 0.1, 0]") + "planner:\n  time_limit: 60\n",
                    encoding="utf-8")
    return str(path)


def _summary(out: Path) -> dict[str, Any]:
    return json.loads((out / "summary.json").read_text())


def _plans(out: Path) -> dict[str, Any]:
    """Each run's plan.json (by folder) without the keys that hold wall-clock times (at any
    depth of its stats: the screen's ``screen_time_s`` is nested)."""
    plans = {}
    for path in sorted(out.rglob("plan.json")):
        plan = json.loads(path.read_text())
        plan["stats"] = _without_times(plan["stats"])
        plans[str(path.parent.relative_to(out))] = plan
    return plans


def _without_times(stats: Any) -> Any:
    if not isinstance(stats, dict):
        return stats
    return {k: _without_times(v) for k, v in stats.items() if not k.endswith("time_s")}


@pytest.mark.slow
def test_pool_and_local_cluster_give_the_same_runs_and_groups(tmp_path: Path) -> None:
    """A 2 x 2 x 2 sweep on 2 worker processes and on a LocalCluster of 2 workers: the same
    statuses, steps, contact calls and objectives, the same plans but for their times, and
    groups that count 4 runs per value: every 0.1 kg run and every run on the floor solved,
    3 kg in the air infeasible."""
    pytest.importorskip("distributed")
    file = _scene(tmp_path)
    results = {}
    for engine, extra in (("pool", ["--plot"]), ("dask", ["--scheduler", "local"])):
        out = tmp_path / engine
        result = CliRunner().invoke(cli, ["batch", file, *SWEEP, "--jobs", "2", "--out",
                                          str(out), "--no-render", "-q", *extra])
        assert result.exit_code == 1, result.output  # 2 of 8 runs are infeasible
        results[engine] = out
    pool, dask = (_summary(results[e]) for e in ("pool", "dask"))
    assert len(pool["rows"]) == 8
    for a, b in zip(pool["rows"], dask["rows"], strict=True):
        assert {k: a[k] for k in SAME} == {k: b[k] for k in SAME}
    assert _plans(results["pool"]) == _plans(results["dask"])
    statuses = {(r["values"]["object.mass"], tuple(r["values"]["goal"])): r["status"]
                for r in pool["rows"]}
    assert statuses == {(0.1, (0.1, 0.1, 0)): "solved", (0.1, (0, 0.2, 0)): "solved",
                        (3, (0.1, 0.1, 0)): "solved", (3, (0, 0.2, 0)): "infeasible"}
    groups = {(g["key"], json.dumps(g["value"])): (g["runs"], g["solved"])
              for g in pool["groups"]}
    assert groups == {("object.mass", "0.1"): (4, 4), ("object.mass", "3"): (4, 2),
                      ("goal", "[0.1, 0.1, 0]"): (4, 4), ("goal", "[0, 0.2, 0]"): (4, 2),
                      ("seed", "0"): (4, 3), ("seed", "1"): (4, 3)}
    assert pool["swept"] == dask["swept"] == ["object.mass", "goal", "seed"]
    header = (results["pool"] / "summary.csv").read_text().splitlines()[0]
    assert header.startswith("scenario,object.mass,goal,seed,file,status")
    assert (results["pool"] / "summary.png").stat().st_size > 10_000
    assert not (results["dask"] / "summary.png").exists()


@pytest.mark.slow
def test_a_killed_sweep_resumes_without_replanning_finished_runs(tmp_path: Path) -> None:
    """Ctrl-C after the first of 4 runs (one worker): exit 130, no summary, no partial
    file. --resume then plans only the others and reads the finished ones back
    unchanged."""
    file = _scene(tmp_path)
    out = tmp_path / "out"
    args = ["batch", file, "--set", "object.mass=0.1,0.2,0.3,0.4", "--jobs", "1", "--out",
            str(out), "--no-render", "-q"]
    proc = subprocess.Popen(vimiqp_argv(args), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 60
    while not list(out.rglob("plan.json")) and time.monotonic() < deadline:
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    assert not (out / "summary.json").exists()
    assert not [p for p in out.rglob(".*")], "partial files left behind"
    finished = {p: (p.read_bytes(), p.stat().st_mtime_ns) for p in out.rglob("plan.json")}
    assert 1 <= len(finished) < 4

    result = CliRunner().invoke(cli, [*args, "--resume"])
    assert result.exit_code == 0, result.output
    rows = _summary(out)["rows"]
    assert [r["status"] for r in rows] == ["solved"] * 4
    resumed = {Path(r["plan"]) for r in rows if r["resumed"]}
    assert resumed == set(finished)
    for path, (data, mtime) in finished.items():
        assert path.read_bytes() == data and path.stat().st_mtime_ns == mtime
    assert f"resumed: {len(finished)} finished runs" in result.output


@pytest.mark.slow
def test_ctrl_c_cancels_the_dask_tasks_and_leaves_no_partial_file(tmp_path: Path) -> None:
    """Ctrl-C once a run has finished on a LocalCluster: exit 130 without a traceback,
    every process gone, no summary, no partial file, no temporary folder; the 0.5 kg lift
    (about 30 s before it gives up) was cancelled, so it has no plan."""
    pytest.importorskip("distributed")
    out, scratch = tmp_path / "out", tmp_path / "tmp"
    scratch.mkdir()
    args = ["batch", _scene(tmp_path), "--set", "object.mass=0.1,0.5", "--set",
            "goal=[0.1,0.1,0],[0,0.2,0]", "--scheduler", "local", "--jobs", "2", "--out",
            str(out), "--no-render", "-q"]
    proc = subprocess.Popen(vimiqp_argv(args), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True,
                            env=os.environ | {"TMPDIR": str(scratch)})
    deadline = time.monotonic() + 60
    while not list(out.rglob("plan.json")) and time.monotonic() < deadline:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and err.strip().splitlines()[-1] == "vimiqp: interrupted", err
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.2)
    else:
        pytest.fail("workers of the LocalCluster still alive after the interrupt")
    assert not (out / "summary.json").exists()
    assert not [p for p in out.rglob(".*")], "partial files left behind"
    assert not list(out.glob("move/object.mass=0.5_goal=0,0.2,0/*"))
    assert list(scratch.iterdir()) == []


def die_on_seed_1(job: BatchJob, events: object) -> BatchRow:
    """A Dask task for the tests: the worker dies hard on seed 1 (as an out-of-memory kill
    would); other jobs return their row without planning."""
    if dict(job.values)["seed"] == 1:
        os._exit(3)
    return BatchRow(job.name, job.file, "solved", verified=True, values=job.values)


@pytest.mark.slow
def test_a_dying_dask_worker_is_an_error_row_and_the_others_go_on(tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    from vimiqp.runs.dask_engine import run_dask

    jobs = sweep_jobs([_scene(tmp_path)], make_sweep([], "0-3"),
                      BatchJob(file="", out=str(tmp_path), render=False))
    rows = run_dask(jobs, "local", 2, work=die_on_seed_1)
    assert [r.status for r in rows] == ["solved", "error", "solved", "solved"]
    assert "worker process died" in rows[1].message and rows[1].values == (("seed", 1),)
