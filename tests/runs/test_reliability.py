"""Reliability (issue 6): interrupts, time limits, missing solvers, failure reports, and
the planner on random worlds.

The interrupt tests run the real command in a subprocess in its own process group and
send SIGINT to the whole group, as a terminal's Ctrl-C does (workers included).
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import multiprocessing
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.commands import vimiqp_argv
from tests.paths import ROOT
from tests.scenes import BOX_TEXT, SQUARE_TEXT
from vimiqp.cli import entry
from vimiqp.cli.common import _reported, _Signalled, _watching_interrupts
from vimiqp.cli.main import cli
from vimiqp.errors import EXIT_TERMINATED, Terminated
from vimiqp.geometry.polygons import centroid, counter_clockwise
from vimiqp.planfile import STATUSES
from vimiqp.runs.worker_process import init_worker, sigint_blocked
from vimiqp.scenario import Environment, Fingers, ObjectShape, Pose, Scenario
from vimiqp.search.forward import plan
from vimiqp.verify import verify_plan

# The T unpeg (33-52 s on the slow 2-core machine of session 15, since goal_first; the
# sagittal unpeg, used before, takes 3 s) is still planning when interrupted after 4 s,
# and a 3 s limit always ends it as a timeout. If it ever solves that quickly, pick
# another scenario.
HARD = ROOT / "scenarios" / "t-unpeg.yaml"
AGAIN_S = 6.0  # after a Ctrl-C, seconds before the second one (see _interrupt)


def _interrupt(args: list[str], after_s: float, terminate: bool = False
               ) -> subprocess.CompletedProcess[str]:
    """Run ``vimiqp ARGS``, send SIGINT to its process group after ``after_s`` seconds
    (Ctrl-C), or with ``terminate`` SIGTERM to the command's process alone (``kill``)."""
    proc = subprocess.Popen(
        vimiqp_argv(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True, cwd=ROOT)
    time.sleep(after_s)
    if terminate:
        os.kill(proc.pid, signal.SIGTERM)
    else:
        os.killpg(proc.pid, signal.SIGINT)
        try:
            proc.wait(timeout=AGAIN_S)
        except subprocess.TimeoutExpired:
            # A Ctrl-C whose KeyboardInterrupt is raised inside an import lock's weakref
            # callback is printed as "Exception ignored" and lost (CI, session 15); a
            # user presses Ctrl-C again, and so does this (docs/design.md, "Failures").
            os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    _wait_group_gone(proc.pid)
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)


def _wait_group_gone(pgid: int, patience_s: float = 10.0) -> None:
    """Every process of the group (workers, manager, resource tracker) has ended."""
    deadline = time.monotonic() + patience_s
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.2)
    pytest.fail(f"processes of group {pgid} still alive after the interrupt")


def _files(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())


@pytest.mark.slow
def test_ctrl_c_during_plan_exits_130_and_writes_nothing(tmp_path: Path) -> None:
    done = _interrupt(["plan", str(HARD), "--out", str(tmp_path)], after_s=4.0)
    assert done.returncode == 130, done.stderr
    assert "Traceback" not in done.stderr
    assert done.stderr.strip().splitlines()[-1] == "vimiqp: interrupted"
    assert _files(tmp_path) == []  # no plan.json, no picture, no temporary file


@pytest.mark.usefixtures("python_sigint")  # the child inherits an ignored SIGINT
@pytest.mark.parametrize("blocked", [True, False])
def test_a_ctrl_c_while_a_worker_still_starts_reaches_it_only_unblocked(blocked: bool) -> None:
    """A spawned process started under ``sigint_blocked`` ignores SIGINT from its first
    instruction, before Python could ignore it (seen on a slow machine: a batch worker's
    KeyboardInterrupt traceback after Ctrl-C); started without it, the same Ctrl-C ends
    the process. And a Ctrl-C of this process inside the block reaches it after."""
    ctx = multiprocessing.get_context("spawn")
    child = ctx.Process(target=time.sleep, args=(1.0,))
    with sigint_blocked() if blocked else contextlib.nullcontext():
        child.start()
    os.kill(child.pid, signal.SIGINT)  # at once: the child is still starting
    child.join(60)
    assert (child.exitcode == 0) is blocked, child.exitcode


@pytest.mark.usefixtures("python_sigint")
def test_a_ctrl_c_inside_the_block_is_raised_when_it_ends() -> None:
    """Sent to the blocking thread itself. A process-wide SIGINT (``os.kill``) may instead
    go to another thread of the process that does not block it (numpy's BLAS starts
    some), where it is ignored: this test did that until session 14, and failed run alone
    while it passed in the whole suite."""
    with pytest.raises(KeyboardInterrupt):
        with sigint_blocked():
            signal.pthread_kill(threading.main_thread().ident or 0, signal.SIGINT)
            time.sleep(0.2)  # held: nothing is raised here
            held = True
    assert held


@pytest.mark.slow
def test_ctrl_c_during_batch_stops_workers_and_writes_no_summary(tmp_path: Path) -> None:
    scenarios = [str(HARD), str(ROOT / "scenarios" / "peg.yaml")]  # peg: about 20 s
    done = _interrupt(["batch", *scenarios, "--jobs", "2", "--out", str(tmp_path)],
                      after_s=5.0)
    assert done.returncode == 130, done.stderr
    assert "Traceback" not in done.stderr and "leaked" not in done.stderr
    assert done.stderr.strip().splitlines()[-1] == "vimiqp: interrupted"
    assert _files(tmp_path) == []  # the workers are gone (checked above) and left nothing


@pytest.mark.slow
@pytest.mark.parametrize("command", ["plan", "batch"])
def test_sigterm_to_the_command_alone_ends_it_and_its_workers(tmp_path: Path,
                                                              command: str) -> None:
    """``kill PID`` (or ``timeout``) of the command only: it ends as Ctrl-C does, exit 143,
    no file left, and no batch worker goes on planning as an orphan (they did: SIGTERM
    ended the command at once, and its spawned workers kept planning)."""
    files = [str(HARD)] if command == "plan" else [str(HARD), str(ROOT / "scenarios" / "peg.yaml")]
    extra = [] if command == "plan" else ["--jobs", "2"]
    done = _interrupt([command, *files, *extra, "--out", str(tmp_path)], after_s=8.0,
                      terminate=True)
    assert done.returncode == 143, done.stderr
    assert "Traceback" not in done.stderr and "leaked" not in done.stderr
    assert done.stderr.strip().splitlines()[-1] == "vimiqp: terminated"
    assert _files(tmp_path) == []


@pytest.mark.slow
@pytest.mark.parametrize("terminate", [False, True])
def test_a_signal_while_the_command_still_imports_gives_its_line(tmp_path: Path,
                                                                 terminate: bool) -> None:
    """A Ctrl-C or SIGTERM 0.8 s after start lands in the libraries' imports on a slow
    machine (about 2 s there) and in the command on a fast one: the same line and status
    either way, never Python's traceback or a silent death."""
    done = _interrupt(["plan", str(HARD), "--out", str(tmp_path)], after_s=0.8,
                      terminate=terminate)
    assert done.returncode == (143 if terminate else 130), done.stderr
    assert "Traceback" not in done.stderr
    assert done.stderr.strip().splitlines()[-1] == (
        "vimiqp: terminated" if terminate else "vimiqp: interrupted")
    assert _files(tmp_path) == []


class _SignalWhileImporting:
    """A module finder that raises ``raised`` when ``vimiqp.cli.main`` is imported: the
    signal's exception as it would surface from the import, whatever the machine's speed."""

    def __init__(self, raised: BaseException) -> None:
        self.raised = raised

    def find_spec(self, name: str, path: object, target: object = None) -> None:
        if name == "vimiqp.cli.main":
            raise self.raised


class _LibraryInterrupt(KeyboardInterrupt):
    """A library's own KeyboardInterrupt subclass: still the user's Ctrl-C."""


@pytest.mark.parametrize(("raised", "status", "line"), [
    (KeyboardInterrupt(), 130, "vimiqp: interrupted"),
    (_LibraryInterrupt(), 130, "vimiqp: interrupted"),
    (Terminated(), 143, "vimiqp: terminated"),
])
def test_the_entry_answers_a_signal_during_the_import(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str],
        raised: BaseException, status: int, line: str) -> None:
    monkeypatch.delitem(sys.modules, "vimiqp.cli.main")
    monkeypatch.setattr(sys, "meta_path", [_SignalWhileImporting(raised), *sys.meta_path])
    previous = signal.getsignal(signal.SIGTERM)
    try:
        with pytest.raises(SystemExit) as exit_:
            entry.main()
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert exit_.value.code == status
    assert capsys.readouterr().err == line + "\n"


@pytest.mark.parametrize("bad", [False, True])
def test_a_command_run_in_process_leaves_the_signal_handlers_as_it_found_them(
        tmp_path: Path, bad: bool) -> None:
    """``reports_errors`` handles SIGINT and SIGTERM only while its command runs: the
    handlers it left behind in a test process made a forked child deaf to SIGTERM."""
    scenario = tmp_path / "broken.yaml"
    scenario.write_text("name: [unclosed\n")
    scenario = scenario if bad else ROOT / "scenarios" / "peg.yaml"
    before = {n: signal.getsignal(n) for n in (signal.SIGINT, signal.SIGTERM)}
    result = CliRunner().invoke(cli, ["validate", str(scenario)])
    assert result.exit_code == (2 if bad else 0), result.output
    assert {n: signal.getsignal(n) for n in before} == before


class _RaisesWhenCollected:
    """Raises ``exc`` from ``__del__``, where Python only prints it: as a signal's exception
    raised inside an import lock's weakref callback is lost."""

    def __init__(self, exc: BaseException) -> None:
        self.exc = exc

    def __del__(self) -> None:
        raise self.exc


def _lose_in_a_finalizer_then_wait(exc: BaseException) -> None:
    _RaisesWhenCollected(exc)  # collected at once: the exception is printed and lost
    time.sleep(5.0)


def _a_worker_that_loses_terminated() -> None:
    init_worker(logging.WARNING)
    _lose_in_a_finalizer_then_wait(Terminated())


def test_a_batch_worker_whose_sigterm_is_lost_still_ends() -> None:
    """Exit 143 at once, not the 5 s of planning on that followed a lost ``Terminated``."""
    child = multiprocessing.get_context("spawn").Process(target=_a_worker_that_loses_terminated)
    child.start()
    child.join(60)
    assert child.exitcode == EXIT_TERMINATED


@pytest.mark.parametrize(("lost", "number", "raised"), [
    (KeyboardInterrupt(), signal.SIGINT, KeyboardInterrupt),
    (_LibraryInterrupt(), signal.SIGINT, KeyboardInterrupt),
    (Terminated(), signal.SIGTERM, Terminated)])
def test_a_signal_lost_in_a_finalizer_is_sent_again_to_the_command(
        lost: BaseException, number: int, raised: type[BaseException]) -> None:
    """The command's handlers see the signal a second time, and its exception is raised in
    ordinary code, well before the 5 s wait ends."""
    started = time.monotonic()
    with pytest.raises(raised):
        with _watching_interrupts() as seen:
            _lose_in_a_finalizer_then_wait(lost)
    assert seen.number == number and time.monotonic() - started < 4.0


def _import_fails() -> None:
    raise ImportError('generic_type: type "ObjSense" is already registered!')


@pytest.mark.parametrize(("number", "status", "line"), [
    (None, None, None),
    (signal.SIGINT, 130, "vimiqp: interrupted"),
    (signal.SIGTERM, 143, "vimiqp: terminated"),
])
def test_an_exception_after_a_signal_is_that_signals_line(
        capsys: pytest.CaptureFixture[str], number: int | None, status: int | None,
        line: str | None) -> None:
    """pybind11 turns a KeyboardInterrupt raised while it initialises a module into an
    ImportError (CI, session 20: a traceback and exit 1 after Ctrl-C); once a signal has
    come, any exception ends the command with that signal's line and status. Without a
    signal the exception is a bug, and is raised as it is."""
    if number is None:
        with pytest.raises(ImportError):
            _reported(_import_fails, _Signalled(None))
        return
    with pytest.raises(SystemExit) as exit_:
        _reported(_import_fails, _Signalled(number))
    assert exit_.value.code == status
    assert capsys.readouterr().err == f"{line}\n"


@pytest.mark.slow
def test_time_limit_is_honoured(tmp_path: Path) -> None:
    """The T unpeg needs much more than 3 s: the plan is a timeout saying what it explored,
    back within 6 s (the slack is the last contact solve and model building)."""
    started = time.perf_counter()
    result = CliRunner().invoke(cli, ["plan", str(HARD), "--time-limit", "3", "--no-render",
                                      "--out", str(tmp_path), "-q"])
    elapsed = time.perf_counter() - started
    assert result.exit_code == 1, result.output
    written = json.loads((tmp_path / "t-unpeg" / "plan.json").read_text())
    assert written["status"] == "timeout" and written["steps"] == []
    assert "time limit of 3 s" in written["message"] and "edges" in written["message"]
    assert elapsed < 6.0, f"took {elapsed:.1f} s for a 3 s limit"


@pytest.mark.slow
def test_missing_solver_is_one_line_naming_it(tmp_path: Path) -> None:
    result = CliRunner().invoke(cli, ["plan", str(ROOT / "scenarios" / "peg.yaml"),
                                      "--solver", "nosuchsolver", "--no-render", "-q",
                                      "--out", str(tmp_path)])
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "nosuchsolver" in lines[0] and "install" in lines[0]
    assert "Traceback" not in result.stderr


SQUARE = SQUARE_TEXT


def _scenario_file(folder: Path, name: str, boundary: str, start: str, goal: str,
                   extra: str = "") -> str:
    path = folder / f"{name}.yaml"
    path.write_text(f"name: {name}\nplane: sagittal\nobject:\n  vertices: {SQUARE}\n{extra}"
                    f"environment:\n  boundary: {boundary}\nstart: {start}\ngoal: {goal}\n"
                    "planner:\n  max_samples: 2\n  time_limit: 30\n", encoding="utf-8")
    return str(path)


def test_no_path_names_the_slices_in_file_and_summary(tmp_path: Path) -> None:
    """Two rooms joined by a 0.1 m tunnel: the 0.2 m square fits through at no angle."""
    tunnel = ("[[-1, 0], [1, 0], [1, 1], [0.05, 1], [0.05, 0.1], [-0.05, 0.1], "
              "[-0.05, 1], [-1, 1]]")
    file = _scenario_file(tmp_path, "tunnel", tunnel, "[-0.5, 0.1, 0]", "[0.5, 0.1, 0]")
    result = CliRunner().invoke(cli, ["plan", file, "--out", str(tmp_path), "--no-render"])
    assert result.exit_code == 1
    written = json.loads((tmp_path / "tunnel" / "plan.json").read_text())
    assert written["status"] == "no_path" and "slice" in written["message"]
    assert "no_path" in result.stdout and "slice" in result.stderr


@pytest.mark.slow
def test_exhausted_counts_rejections_per_reason(tmp_path: Path) -> None:
    """A 50 kg block against floor friction (49 N) and two 10 N fingers: every motion is
    rejected, by the quasi-static screen before any contact call (its knots cannot balance
    with 20 N of finger force), and both the file and the summary say so."""
    file = _scenario_file(tmp_path, "heavy", BOX_TEXT,
                          "[0, 0.1, 0]", "[0.15, 0.1, 0]", extra="  mass: 50\n")
    result = CliRunner().invoke(cli, ["plan", file, "--out", str(tmp_path), "--no-render"])
    assert result.exit_code == 1
    written = json.loads((tmp_path / "heavy" / "plan.json").read_text())
    assert written["status"] == "exhausted"
    stats = written["stats"]
    assert stats["rejections"].get("quasi-static screen", 0) >= 1
    assert stats["cto_calls"] == 0
    assert stats["edges_tried"] >= 1 and stats["samples_tried"] >= stats["edges_tried"]
    assert "quasi-static screen" in written["message"]
    assert f"{stats['edges_tried']} edges" in result.stdout
    assert "rejected: " in result.stdout and "quasi-static screen" in result.stdout


@st.composite
def _worlds(draw: st.DrawFn) -> Scenario:
    """A random convex polygon (3-7 vertices, 0.1-0.3 m across) resting on the floor of a
    random box, to be moved along the floor; sagittal or traversal plane."""
    n = draw(st.integers(3, 7))
    angles = sorted(draw(st.lists(st.floats(0, 2 * math.pi), min_size=n, max_size=n,
                                  unique=True)))
    radii = draw(st.lists(st.floats(0.5, 1.0), min_size=n, max_size=n))
    from shapely.geometry import MultiPoint

    hull = MultiPoint([(r * math.cos(a), r * math.sin(a))
                       for a, r in zip(angles, radii, strict=True)]).convex_hull
    if hull.geom_type != "Polygon" or hull.area < 0.05:
        hull = MultiPoint([(1, 0), (-0.5, 0.8), (-0.5, -0.8)]).convex_hull
    size = draw(st.floats(0.1, 0.3))
    scale = size / max(hull.bounds[2] - hull.bounds[0], hull.bounds[3] - hull.bounds[1])
    pts = [(x * scale, y * scale) for x, y in list(hull.exterior.coords)[:-1]]
    cx, cy = centroid(pts)
    body = counter_clockwise([(x - cx, y - cy) for x, y in pts])  # body origin at the com
    xs, ys = [p[0] for p in body], [p[1] for p in body]
    width = draw(st.floats(0.6, 1.5))
    height = draw(st.floats(max(ys) - min(ys) + 0.1, 1.0))
    lo, hi = -min(xs) + 0.01, width - max(xs) - 0.01
    start_x, goal_x = draw(st.floats(lo, hi)), draw(st.floats(lo, hi))
    box = ((0.0, 0.0), (width, 0.0), (width, height), (0.0, height))
    base = Scenario(name="random", plane=draw(st.sampled_from(["sagittal", "traversal"])),
                    object=ObjectShape(body, mass=0.1), environment=Environment(box),
                    start=Pose(start_x, -min(ys), 0.0), goal=Pose(goal_x, -min(ys), 0.0),
                    fingers=Fingers(2, 10.0))
    return base


@pytest.mark.slow
@settings(max_examples=6, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(_worlds())
def test_planner_on_random_worlds_returns_a_status_and_solved_plans_verify(
        scenario: Scenario) -> None:
    """No exception on any random world; whatever is solved passes the verifier. Bounded
    by work (``max_samples``), not by the clock: with a 5-s limit the path depended on the
    machine's speed (one of the six worlds needs about 3 s quiet); 600 s is never reached."""
    options = scenario.planner.with_overrides(time_limit=600.0, max_samples=2)
    result = plan(scenario, options, np.random.default_rng(0))
    assert result.status in STATUSES
    if result.status == "solved":
        verification = verify_plan(result, scenario)
        assert verification.passed, [c.as_dict() for c in verification.failures]
        assert result.steps[-1].pose == pytest.approx(scenario.goal.as_tuple(), abs=1e-6)
    else:
        assert result.message  # a failure always says why
