"""Plan many scenario files in parallel worker processes.

``run_batch`` runs ``vimiqp.runs.pipeline.plan_to_folder`` for many scenario files in
worker processes (spawn/forkserver context, so no solver state is shared by forking):
each file becomes one ``BatchRow``, whatever happens to it. A bad file is a ``bad_input``
row, a worker exception an ``error`` row with its one-line message, a worker process that
dies is retried once alone and then an ``error`` row; the other scenarios go on. A work
function may return a ``Delivery`` whose files this process writes (``runs.transfer``).

Nothing here prints: progress goes to an ``on_event`` callback, logs to ``logging``.
"""

from __future__ import annotations

import dataclasses
import logging
import multiprocessing
import traceback
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from vimiqp.errors import ScenarioError, VimiqpError
from vimiqp.options import PlannerOptions
from vimiqp.planfile import FinalCto, SearchStats
from vimiqp.runs.pipeline import PlanOutcome, plan_to_folder
from vimiqp.runs.worker_process import init_worker, run_in_worker, sigint_blocked, stop_workers
from vimiqp.scenario import Pose, Scenario
from vimiqp.scenario.reader import load_scenario
from vimiqp.simulate.options import SimulationOptions

log = logging.getLogger(__name__)

SUMMARY_FORMAT = "vimiqp.batch/1"
ROW_STATUSES = ("solved", "no_path", "infeasible", "exhausted", "timeout", "error",
                "bad_input")
CSV_COLUMNS = ("scenario", "file", "status", "time_s", "steps", "cto_calls", "gap",
               "objective", "verified", "message", "plan")
# --simulate: the simulation's figures (docs/simulation.md), after the other columns
SIMULATION_COLUMNS = ("sim_passed", "sim_final_error_m", "sim_final_angle_deg",
                      "sim_worst_tracking_m", "sim_divergence_step", "sim_time_s")
Event = dict[str, Any]
OnEvent = Callable[[Event], None]
Values = tuple[tuple[str, Any], ...]  # a sweep's (key, value) pairs, in the sweep's order


@dataclass(frozen=True)
class BatchJob:
    """One scenario file to plan; ``None`` options keep the scenario's own values.

    ``time_limit`` is seconds for the whole plan; ``out`` the folder that gets NAME/, or,
    with ``out_is_folder``, the folder of the plan itself. ``goal`` (m, m, rad) replaces
    the scenario's goal; ``overrides`` are further planner options (name, value); ``explore``
    doubles the motions per edge and turns on every proposal kind. ``scenario``, when set,
    is the scenario already read and checked (``file`` then only names it); ``values`` are
    the sweep's values of this run and ``run_key`` its identity (``vimiqp.runs.sweep``)."""

    file: str
    out: str = "outputs"
    seed: int | None = None
    time_limit: float | None = None
    solver: str | None = None
    render: bool = True
    incremental: bool | None = None
    goal: tuple[float, float, float] | None = None
    overrides: tuple[tuple[str, Any], ...] = ()
    out_is_folder: bool = False
    explore: bool = False  # PlannerOptions.explored(), after the overrides
    simulate: bool = False  # also run a solved plan in MuJoCo (default SimulationOptions)
    scenario: Scenario | None = None
    values: Values = ()
    run_key: str = ""

    def folder(self, name: str) -> Path:
        """Where the plan of scenario ``name`` goes."""
        return Path(self.out) if self.out_is_folder else Path(self.out) / name

    @property
    def name(self) -> str:
        """The scenario's name (the file's stem until the file is read)."""
        return self.scenario.name if self.scenario is not None else Path(self.file).stem

    def error_row(self, message: str) -> BatchRow:
        """The ``error`` row of this job (a worker that died, a result that was lost)."""
        return BatchRow(self.name, self.file, "error", message=message, values=self.values)


@dataclass(frozen=True)
class BatchRow:
    """The outcome of one job. ``status`` is a plan status, ``error`` or ``bad_input``;
    ``time_s`` the planner's own planning time (s); ``verified`` None without a plan;
    ``values`` the sweep's values of the run; ``resumed`` that ``--resume`` found the plan
    already made (the row is read from it)."""

    scenario: str
    file: str
    status: str
    time_s: float | None = None
    steps: int = 0
    cto_calls: int = 0
    gap: float | None = None
    objective: float | None = None
    verified: bool | None = None
    message: str = ""
    plan: str | None = None
    sim_passed: bool | None = None  # --simulate: None when not simulated
    sim_final_error_m: float | None = None
    sim_final_angle_deg: float | None = None
    sim_worst_tracking_m: float | None = None
    sim_divergence_step: int | None = None
    sim_time_s: float | None = None
    values: Values = ()
    resumed: bool = False

    def as_dict(self) -> dict[str, Any]:
        """Every field (the sweep's values as a mapping); the simulation's only when the
        row was simulated."""
        out = dataclasses.asdict(self) | {"values": dict(self.values)}
        if self.sim_passed is None:
            for name in SIMULATION_COLUMNS:
                del out[name]
        return out


class Delivery(Protocol):
    """What a work function may return instead of a row: ``deliver`` writes its files here,
    in the batch's own process, and returns the row."""

    def deliver(self) -> BatchRow: ...


def row_from_outcome(file: str, outcome: PlanOutcome) -> BatchRow:
    """The summary row of a planned scenario."""
    result = outcome.plan
    search = result.stats.search or SearchStats()
    final = search.final_cto or FinalCto()
    row = BatchRow(scenario=result.scenario, file=file, status=result.status,
                   time_s=result.stats.planning_time_s, steps=len(result.steps),
                   cto_calls=search.cto_calls, gap=final.gap, objective=final.objective,
                   verified=outcome.verification.passed, message=result.message,
                   plan=str(outcome.path))
    sim = result.stats.simulation
    if sim is None:
        return row
    return dataclasses.replace(row, sim_passed=sim.passed,
                               sim_final_error_m=sim.final_position_error_m,
                               sim_final_angle_deg=sim.final_angle_error_deg,
                               sim_worst_tracking_m=sim.worst_tracking_error_m,
                               sim_divergence_step=sim.first_divergence_step,
                               sim_time_s=sim.wall_time_s)


def plan_job(job: BatchJob, events: Any = None) -> BatchRow:
    """Plan one job (in a worker process; the batch's and the benchmark's); never raises
    for a scenario's own failure.

    ``events`` is a queue (or None) that gets ``{"file", "kind": "progress", ...}``."""
    try:
        scenario = job.scenario if job.scenario is not None else load_scenario(job.file)
    except ScenarioError as exc:
        return BatchRow(Path(job.file).stem, job.file, "bad_input", message=str(exc))

    def progress(event: dict[str, Any]) -> None:
        if events is not None:
            events.put({"file": job.file, "kind": "progress", **event})
    try:
        scenario, options = job_inputs(job, scenario)
        folder = job.folder(scenario.name)
        folder.mkdir(parents=True, exist_ok=True)
        simulate = SimulationOptions() if job.simulate else None
        row = row_from_outcome(job.file, plan_to_folder(scenario, options, folder, job.render,
                                                        progress, simulate=simulate))
        return dataclasses.replace(row, values=job.values)
    except VimiqpError as exc:
        return BatchRow(scenario.name, job.file, "error", message=one_line(exc),
                        values=job.values)
    except Exception as exc:  # a planner bug must cost one row, not the batch
        log.debug("planning %s crashed:\n%s", job.file, traceback.format_exc())
        return BatchRow(scenario.name, job.file, "error",
                        message=f"{type(exc).__name__}: {one_line(exc)}", values=job.values)


def job_inputs(job: BatchJob, scenario: Scenario) -> tuple[Scenario, PlannerOptions]:
    """The job's scenario (with the job's goal, if it gives one) and planner options."""
    if job.goal is not None:
        scenario = dataclasses.replace(scenario, goal=Pose(*job.goal))
    options = scenario.planner.with_overrides(
        seed=job.seed, time_limit=job.time_limit, solver=job.solver,
        incremental=job.incremental, **dict(job.overrides))
    return scenario, options.explored() if job.explore else options


def one_line(exc: BaseException) -> str:
    """An exception's message on one line (at most 300 characters)."""
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= 300 else text[:297] + "..."


def check_files(files: Sequence[str]) -> tuple[list[BatchRow], list[str]]:
    """Read every scenario file up front: (bad_input rows, files to plan). Two files with
    the same scenario name would write the same OUT/NAME/, so the second is refused."""
    bad: list[BatchRow] = []
    good: list[str] = []
    names: dict[str, str] = {}
    for file in files:
        try:
            name = load_scenario(file).name
        except (ScenarioError, UnicodeDecodeError) as exc:
            bad.append(BatchRow(Path(file).stem, file, "bad_input", message=one_line(exc)))
            continue
        except Exception as exc:  # a crashing checker still costs only this file's row
            bad.append(BatchRow(Path(file).stem, file, "bad_input",
                                message=f"{file}: <internal>: the validator crashed "
                                        f"({type(exc).__name__}: {one_line(exc)})"))
            continue
        if name in names:
            bad.append(BatchRow(name, file, "bad_input",
                                message=f"{file}: name: {name!r} is also the name of "
                                        f"{names[name]} (both would write the same folder)"))
            continue
        names[name] = file
        good.append(file)
    return bad, good


Work = Callable[[BatchJob, Any], BatchRow | Delivery]
WORKER_DIED = "the worker process died (killed, out of memory or a crash in native code)"


def run_batch(jobs: Sequence[BatchJob], workers: int, on_event: OnEvent | None = None,
              work: Work = plan_job) -> list[BatchRow]:
    """Run every job in ``workers`` processes; one row per job, in the jobs' order.

    ``on_event`` gets ``{"job": index, "file", "kind": "started" | "progress" | "done",
    ...}`` in this process ("done" carries the ``row``). A ``Delivery`` is delivered (its
    files written) here as soon as its job ends. A KeyboardInterrupt stops the workers
    (SIGTERM, then SIGKILL after a grace period) and propagates. ``work`` must be a
    module-level function (it is pickled into the workers)."""
    rows: dict[int, BatchRow] = {}
    lost = _run_pool(list(enumerate(jobs)), workers, on_event, work, rows)
    for index, job in lost:  # alone in its own pool, so a crash is blamed on its own job
        for _, dead in _run_pool([(index, job)], 1, on_event, work, rows):
            rows[index] = dead.error_row(f"{WORKER_DIED}, twice")
            _emit(on_event, {"job": index, "file": dead.file, "kind": "done",
                             "row": rows[index]})
    return [rows[i] for i in range(len(jobs))]


def _run_pool(items: list[tuple[int, BatchJob]], workers: int, on_event: OnEvent | None,
              work: Work, rows: dict[int, BatchRow]) -> list[tuple[int, BatchJob]]:
    """Run ``items`` in one pool, filling ``rows``; return the items lost to a dead worker."""
    ctx = multiprocessing.get_context("spawn")  # no forked copies of solver state
    lost: list[tuple[int, BatchJob]] = []
    with sigint_blocked():
        manager = ctx.Manager()
    with manager:  # the manager process ignores SIGINT itself
        events = manager.Queue()
        executor = ProcessPoolExecutor(max_workers=max(1, min(workers, len(items))),
                                       mp_context=ctx, initializer=init_worker,
                                       initargs=(logging.getLogger().getEffectiveLevel(),))
        try:
            with sigint_blocked():  # the workers start as the jobs are submitted
                futures = {executor.submit(run_in_worker, work, job, _Tagged(events, i)):
                           (i, job) for i, job in items}
            pending: set[Future[BatchRow | Delivery]] = set(futures)
            while pending:
                done, pending = wait(pending, timeout=0.25, return_when=FIRST_COMPLETED)
                _drain(events, on_event)
                for future in done:
                    index, job = futures[future]
                    row = _collect(future, job)
                    if row is None:
                        lost.append((index, job))
                        continue
                    rows[index] = row
                    _emit(on_event, {"job": index, "file": job.file, "kind": "done",
                                     "row": row})
            _drain(events, on_event)
        except BaseException:
            stop_workers(executor)
            raise
        executor.shutdown(wait=True)
    return lost


def _collect(future: Future[BatchRow | Delivery], job: BatchJob) -> BatchRow | None:
    """The row of a finished future (its files delivered); None when its worker died."""
    try:
        result = future.result()
    except BrokenProcessPool:
        return None
    except Exception as exc:  # e.g. a result that cannot be pickled back
        return job.error_row(f"{type(exc).__name__}: {one_line(exc)}")
    return result if isinstance(result, BatchRow) else result.deliver()


@dataclass(frozen=True)
class _Tagged:
    """The events queue as one job's worker sees it: every event names the job's index."""

    queue: Any
    index: int

    def put(self, event: Event) -> None:
        self.queue.put({"job": self.index, **event})


def _drain(events: Any, on_event: OnEvent | None) -> None:
    while True:
        try:
            event = events.get_nowait()
        except Exception:  # queue.Empty, or the manager already gone
            return
        _emit(on_event, event)


def _emit(on_event: OnEvent | None, event: Event) -> None:
    if on_event is not None:
        on_event(event)


def exit_status(rows: Sequence[BatchRow]) -> int:
    """0 if every scenario is solved and verified, 2 if no file could be read, else 1."""
    if rows and all(r.status == "solved" and r.verified for r in rows):
        return 0
    if all(r.status == "bad_input" for r in rows):
        return 2
    return 1
