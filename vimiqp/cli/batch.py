"""``vimiqp batch FILE...``: plan many scenarios and sweeps in parallel (worker processes or
Dask), with a live table, a summary of the runs and of every swept key's groups."""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import click
from rich.live import Live
from rich.table import Table

from vimiqp.cli.common import (
    JOBS,
    SECONDS,
    SEED,
    reports_errors,
    setup_logging,
    stderr,
    stdout,
    writable_folder,
)
from vimiqp.runs.batch import BatchJob, BatchRow, OnEvent, check_files, exit_status, run_batch
from vimiqp.runs.summary import Group, group_rows, value_keys, write_sweep_summary
from vimiqp.runs.sweep import make_sweep, sweep_jobs, value_text
from vimiqp.runs.transfer import finished_row, ship_job

STATUS_STYLE = {"solved": "green", "error": "bold red", "bad_input": "bold red",
                "running": "cyan", "queued": "dim"}
NUMERIC = ("time (s)", "steps", "contact calls", "final gap", "runs", "solved", "success",
           "median time (s)", "sim error (cm)")


@click.command("batch")
@click.argument("files", nargs=-1, required=True, metavar="FILE...")
@click.option("--jobs", "-j", type=JOBS, default=None,
              help="Worker processes (default: the number of cores); with --scheduler local, "
                   "the LocalCluster's workers.")
@click.option("--out", default="outputs", show_default=True,
              help="Output folder: OUT/NAME/ per scenario (OUT/NAME/KEY=V_.../ per run of a "
                   "sweep), OUT/summary.{json,csv}, OUT/groups.csv.")
@click.option("--time-limit", type=SECONDS, default=None,
              help="Seconds for each plan (default: each scenario's planner.time_limit).")
@click.option("--seed", type=SEED, default=None, help="Random seed (default: planner.seed).")
@click.option("--seeds", default=None, metavar="A-B,...",
              help="Plan each scenario (and variant) with every seed, e.g. 0-9 or 0,3,5-7.")
@click.option("--set", "sets", multiple=True, metavar="KEY=V1,V2,...",
              help="Sweep a scenario key by its dotted path (e.g. friction.finger=0.1,0.2; "
                   "values in the file's units and YAML syntax). Repeatable: the batch runs "
                   "the cross product of the files, every --set and --seeds.")
@click.option("--resume", is_flag=True,
              help="Skip the runs whose folder already holds a finished plan of the same "
                   "scenario and options (a sweep goes on where it stopped).")
@click.option("--plot", is_flag=True,
              help="Draw success rate and median time against each swept key: "
                   "OUT/summary.png.")
@click.option("--scheduler", default=None, metavar="local|tcp://HOST:PORT",
              help="Run the plans as Dask tasks: on a LocalCluster of --jobs workers, or on "
                   "the running cluster at that address (needs vimiqp[dask]).")
@click.option("--solver", default=None, help="MILP solver (default: highs).")
@click.option("--full", is_flag=True, help="Re-solve the whole trajectory at every edge.")
@click.option("--max-samples", type=click.IntRange(min=1), default=None,
              help="Sampled motions per roadmap edge (default: each planner.max_samples).")
@click.option("--explore", is_flag=True,
              help="Twice the motions per edge, no edge given up early, and every "
                   "proposal kind at every edge.")
@click.option("--no-render", is_flag=True, help="Do not draw plan.png and plan.gif.")
@click.option("--simulate", is_flag=True,
              help="Also run each solved plan in MuJoCo (docs/simulation.md): its figures go "
                   "to the summary's sim_* columns; the exit status stays the plans'.")
@click.option("-q", "--quiet", is_flag=True, help="No live table, warnings only.")
@reports_errors
def batch(files: tuple[str, ...], jobs: int | None, out: str, time_limit: float | None,
          seed: int | None, seeds: str | None, sets: tuple[str, ...], resume: bool,
          plot: bool, scheduler: str | None, solver: str | None, full: bool,
          max_samples: int | None, explore: bool, no_render: bool, simulate: bool,
          quiet: bool) -> None:
    """Plan every scenario FILE (every run of a sweep) in parallel; print and write a summary.

    Exit 0 if every run is solved (and verified), 1 otherwise, 2 on bad input: a file
    that cannot be read is a row of the summary and the others go on, but a bad --set
    value stops the batch before anything is planned. A crashing run is an error row,
    never the end of the batch; Ctrl-C stops the workers (or cancels the Dask tasks) and
    exits 130 without writing the summary; the runs already finished stay for --resume."""
    setup_logging(-1 if quiet else 0)
    _check_engine(scheduler, jobs, seed, seeds)
    sweep = make_sweep(sets, seeds)  # a bad --set is known before any file is read
    writable_folder(Path(out))  # the summary goes there: know it before planning anything
    bad, good = check_files(files)
    for row in bad:  # each unreadable file's one line, as validate prints it
        click.echo(row.message, err=True)
    template = BatchJob(file="", out=out, seed=seed, time_limit=time_limit, solver=solver,
                        render=not no_render, incremental=False if full else None,
                        overrides=(("max_samples", max_samples),), explore=explore,
                        simulate=simulate)
    runs = sweep_jobs(good, sweep, template)  # every variant checked: nothing runs before
    found = {i: finished_row(job) for i, job in enumerate(runs)} if resume else {}
    finished = {i: row for i, row in found.items() if row is not None}
    todo = [i for i in range(len(runs)) if i not in finished]
    workers = jobs or os.cpu_count() or 1
    board = _Board(files, bad, runs, finished)

    def run(on_event: OnEvent | None) -> list[BatchRow]:
        if not todo:
            return []
        tagged = None if on_event is None else _retag(on_event, todo)
        chosen = [runs[i] for i in todo]
        if scheduler is None:
            return run_batch(chosen, workers, tagged, work=ship_job)
        from vimiqp.runs.dask_engine import run_dask  # dask only when asked for

        return run_dask(chosen, scheduler, workers, tagged)

    if quiet or not stderr.is_terminal:
        planned = run(None)
    else:
        # The board renders itself at every refresh, so running times tick between events.
        with Live(board, console=stderr, transient=True, refresh_per_second=2):
            planned = run(board.update)
    by_index = finished | dict(zip(todo, planned, strict=True))
    rows = _in_file_order(files, bad + [by_index[i] for i in range(len(runs))])
    swept = sweep.swept(good)
    settings = {"files": list(files), "jobs": workers, "time_limit": time_limit, "seed": seed,
                "solver": solver, "full": full, "render": not no_render,
                "max_samples": max_samples, "explore": explore, "simulate": simulate,
                **sweep.settings(),
                "resume": resume, "scheduler": scheduler}
    paths = write_sweep_summary(rows, Path(out), settings, swept)
    _report(rows, group_rows(rows, swept), len(finished), simulate)
    if plot:
        _plot(rows, swept, Path(out))
    stdout.print(f"summary: {', '.join(map(str, paths))}")
    raise SystemExit(exit_status(rows))


def _check_engine(scheduler: str | None, jobs: int | None, seed: int | None,
                  seeds: str | None) -> None:
    if seed is not None and seeds is not None:
        raise click.UsageError("--seed and --seeds: give one of them")
    if scheduler is None or scheduler == "local":
        return
    scheme, sep, rest = scheduler.partition("://")
    if not sep or scheme not in ("tcp", "tls") or not rest:
        raise click.BadParameter(f"expected local or tcp://HOST:PORT (got {scheduler!r})",
                                 param_hint="--scheduler")
    if jobs is not None:
        raise click.UsageError("--jobs: the workers of a running cluster are its own "
                               "(--jobs sizes only --scheduler local)")


def _retag(on_event: OnEvent, todo: Sequence[int]) -> OnEvent:
    """Events of the jobs run (numbered among them) as events of the sweep's runs."""
    def tagged(event: dict[str, Any]) -> None:
        on_event(event | {"job": todo[event["job"]]})
    return tagged


def _report(rows: list[BatchRow], groups: tuple[Group, ...], resumed: int,
            simulate: bool = False) -> None:
    stdout.print(summary_table(rows, simulate))
    if groups:
        stdout.print(groups_table(groups))
    if resumed:
        stdout.print(f"resumed: {resumed} finished runs read from their folders, not planned")
    for row in rows:  # the why of each failure, one line each (too long for a column)
        if row.status != "solved" or not row.verified:
            name = f"{row.scenario} {_values(row.values)}" if row.values else row.scenario
            stdout.print(f"{name}: {row.status}: {row.message or 'verification failed'}",
                         markup=False, highlight=False, soft_wrap=True)


def _plot(rows: list[BatchRow], swept: tuple[str, ...], out: Path) -> None:
    if not swept:
        stdout.print("plot: nothing was swept (no --set or --seeds with two values or more, "
                     "one file), so no summary.png")
        return
    from vimiqp.render.summary import draw_summary  # matplotlib only when drawing

    stdout.print(f"plot: {draw_summary(group_rows(rows, swept), swept, out / 'summary.png')}")


def _in_file_order(files: tuple[str, ...], rows: list[BatchRow]) -> list[BatchRow]:
    order = {f: i for i, f in enumerate(files)}
    return sorted(rows, key=lambda r: order.get(r.file, len(order)))


def summary_table(rows: list[BatchRow], simulate: bool = False) -> Table:
    """The final table: scenario, the values of each run, status, planning time (s),
    steps, contact calls, final gap and verify; with ``simulate`` also the simulation's
    final error (cm) and its verdict."""
    keys = value_keys(rows)
    table = Table(title="vimiqp batch")
    table.add_column("scenario", no_wrap=True)  # names whole, even in 80 columns
    for key in keys:  # the swept keys whole too; the numbers' headers wrap instead
        table.add_column(key, no_wrap=True)
    names = ("status", "time (s)", "steps", "contact calls", "final gap", "verify")
    for name in names + (("sim error (cm)", "simulate") if simulate else ()):
        table.add_column(name, justify="right" if name in NUMERIC else "left")
    for r in rows:
        values = dict(r.values)
        cells = [r.scenario, *(_value(values.get(k, "-")) for k in keys),
                 _styled(r.status), _num(r.time_s, "{:.1f}"), str(r.steps),
                 str(r.cto_calls), _num(r.gap, "{:.1e}"),
                 "-" if r.verified is None else ("pass" if r.verified else "[red]FAIL")]
        if simulate:
            error = None if r.sim_final_error_m is None else 100 * r.sim_final_error_m
            cells += [_num(error, "{:.2f}"),
                      "-" if r.sim_passed is None else ("pass" if r.sim_passed else "[red]FAIL")]
        table.add_row(*cells)
    return table


def groups_table(groups: Sequence[Group]) -> Table:
    """Per swept key and value: runs, solved (and verified), success rate, and the median
    planning time of the solved runs (s)."""
    table = Table(title="groups: success rate and median time of the solved runs")
    for name in ("key", "value", "runs", "solved", "success", "median time (s)"):
        table.add_column(name, justify="right" if name in NUMERIC else "left")
    for g in groups:
        table.add_row(g.key, _value(g.value), str(g.runs), str(g.solved),
                      f"{100 * g.success_rate:.0f} %", _num(g.median_time_s, "{:.1f}"))
    return table


def _value(value: Any) -> str:
    return value_text(value).replace("[", r"\[")  # not rich markup


def _values(values: Sequence[tuple[str, Any]]) -> str:
    return " ".join(f"{key}={value_text(value)}" for key, value in values)


def _num(value: float | None, fmt: str) -> str:
    return "-" if value is None else fmt.format(value)


def _styled(status: str) -> str:
    style = STATUS_STYLE.get(status, "yellow")
    return f"[{style}]{status}[/{style}]"


class _Board:
    """The live table's state: one line per run (and per unreadable file), updated from
    the workers' events."""

    def __init__(self, files: tuple[str, ...], bad: list[BatchRow], runs: list[BatchJob],
                 finished: dict[int, BatchRow]) -> None:
        order = {f: i for i, f in enumerate(files)}
        entries = [(order.get(r.file, 0), ("bad", k), r.scenario) for k, r in enumerate(bad)]
        entries += [(order.get(job.file, 0), ("job", i), _run_name(job))
                    for i, job in enumerate(runs)]
        self.lines: dict[tuple[str, int], dict[str, Any]] = {
            key: {"scenario": name, "status": "queued", "steps": 0, "cto_calls": 0,
                  "started": None, "time": None}
            for _, key, name in sorted(entries, key=lambda e: e[0])}
        for k, row in enumerate(bad):
            self.lines[("bad", k)]["status"] = row.status
        for i, row in finished.items():
            self._finish(self.lines[("job", i)], row)

    def update(self, event: dict[str, Any]) -> None:
        line = self.lines.get(("job", event.get("job", -1)))
        if line is None:
            return
        if event["kind"] == "started":
            line.update(status="running", started=time.perf_counter())
        elif event["kind"] == "progress":
            line.update(steps=event.get("steps", 0), cto_calls=event.get("cto_calls", 0))
        elif event["kind"] == "done":
            self._finish(line, event["row"])

    @staticmethod
    def _finish(line: dict[str, Any], row: BatchRow) -> None:
        line.update(status=row.status, steps=row.steps, cto_calls=row.cto_calls,
                    time=row.time_s)

    def __rich__(self) -> Table:
        return self.table()

    def table(self) -> Table:
        """Run, status, time so far (s), steps and contact calls of each run."""
        table = Table(title="vimiqp batch (running)")
        for name in ("scenario", "status", "time (s)", "steps", "contact calls"):
            table.add_column(name, justify="right" if name in NUMERIC else "left")
        now = time.perf_counter()
        for line in self.lines.values():
            elapsed = line["time"]
            if elapsed is None and line["started"] is not None and line["status"] == "running":
                elapsed = now - line["started"]
            table.add_row(line["scenario"], _styled(line["status"]), _num(elapsed, "{:.1f}"),
                          str(line["steps"]), str(line["cto_calls"]))
        return table


def _run_name(job: BatchJob) -> str:
    return _value(f"{job.name} {_values(job.values)}") if job.values else job.name
