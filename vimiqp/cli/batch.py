"""``vimiqp batch FILE...``: plan many scenarios in parallel, with a live table and a summary."""

from __future__ import annotations

import dataclasses
import os
import time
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
from vimiqp.runs.batch import BatchJob, BatchRow, check_files, exit_status, run_batch, write_summary

STATUS_STYLE = {"solved": "green", "error": "bold red", "bad_input": "bold red",
                "running": "cyan", "queued": "dim"}
NUMERIC = ("time (s)", "steps", "contact calls", "final gap", "sim error (cm)")


@click.command("batch")
@click.argument("files", nargs=-1, required=True, metavar="FILE...")
@click.option("--jobs", "-j", type=JOBS, default=None,
              help="Worker processes (default: the number of cores).")
@click.option("--out", default="outputs", show_default=True,
              help="Output folder: OUT/NAME/plan.json per scenario, OUT/summary.{json,csv}.")
@click.option("--time-limit", type=SECONDS, default=None,
              help="Seconds for each plan (default: each scenario's planner.time_limit).")
@click.option("--seed", type=SEED, default=None, help="Random seed (default: planner.seed).")
@click.option("--solver", default=None, help="MILP solver (default: highs).")
@click.option("--full", is_flag=True, help="Re-solve the whole trajectory at every edge.")
@click.option("--max-samples", type=click.IntRange(min=1), default=None,
              help="Sampled motions per roadmap edge (default: each planner.max_samples).")
@click.option("--explore", is_flag=True,
              help="Twice the motions per edge, and every proposal kind at every edge.")
@click.option("--no-render", is_flag=True, help="Do not draw plan.png and plan.gif.")
@click.option("--simulate", is_flag=True,
              help="Also run each solved plan in MuJoCo (docs/simulation.md): its figures go "
                   "to the summary's sim_* columns; the exit status stays the plans'.")
@click.option("-q", "--quiet", is_flag=True, help="No live table, warnings only.")
@reports_errors
def batch(files: tuple[str, ...], jobs: int | None, out: str, time_limit: float | None,
          seed: int | None, solver: str | None, full: bool, max_samples: int | None,
          explore: bool, no_render: bool, simulate: bool, quiet: bool) -> None:
    """Plan every scenario FILE in parallel worker processes; print and write a summary.

    Exit 0 if every scenario is solved (and verified), 1 otherwise, 2 if no file could
    be read. A broken file or a crashing scenario is a row of the summary, never the end
    of the batch; Ctrl-C stops the workers and exits 130 without writing the summary."""
    setup_logging(-1 if quiet else 0)
    writable_folder(Path(out))  # the summary goes there: know it before planning anything
    bad, good = check_files(files)
    for row in bad:  # each unreadable file's one line, as validate prints it
        click.echo(row.message, err=True)
    template = BatchJob(file="", out=out, seed=seed, time_limit=time_limit, solver=solver,
                        render=not no_render, incremental=False if full else None,
                        overrides=(("max_samples", max_samples),), explore=explore,
                        simulate=simulate)
    workers = jobs or os.cpu_count() or 1
    board = _Board(files, bad)
    todo = [dataclasses.replace(template, file=f) for f in good]
    if quiet or not stderr.is_terminal:
        planned = run_batch(todo, workers) if todo else []
    else:
        # The board renders itself at every refresh, so running times tick between events.
        with Live(board, console=stderr, transient=True, refresh_per_second=2):
            planned = run_batch(todo, workers, board.update) if todo else []
    rows = _in_file_order(files, bad + planned)
    settings = {"files": list(files), "jobs": workers, "time_limit": time_limit, "seed": seed,
                "solver": solver, "full": full, "render": not no_render,
                "max_samples": max_samples, "explore": explore, "simulate": simulate}
    json_path, csv_path = write_summary(rows, Path(out), settings)
    stdout.print(summary_table(rows, simulate))
    for row in rows:  # the why of each failure, one line each (too long for a column)
        if row.status != "solved" or not row.verified:
            stdout.print(f"{row.scenario}: {row.status}: {row.message or 'verification failed'}",
                         markup=False, highlight=False, soft_wrap=True)
    stdout.print(f"summary: {json_path}, {csv_path}")
    raise SystemExit(exit_status(rows))


def _in_file_order(files: tuple[str, ...], rows: list[BatchRow]) -> list[BatchRow]:
    order = {f: i for i, f in enumerate(files)}
    return sorted(rows, key=lambda r: order.get(r.file, len(order)))


def summary_table(rows: list[BatchRow], simulate: bool = False) -> Table:
    """The final table: scenario, status, planning time (s), steps, contact calls,
    final gap and verify; with ``simulate`` also the simulation's final error (cm) and
    its verdict."""
    table = Table(title="vimiqp batch")
    table.add_column("scenario", no_wrap=True)  # names whole, even in 80 columns
    names = ("status", "time (s)", "steps", "contact calls", "final gap", "verify")
    for name in names + (("sim error (cm)", "simulate") if simulate else ()):
        table.add_column(name, justify="right" if name in NUMERIC else "left")
    for r in rows:
        cells = [r.scenario, _styled(r.status), _num(r.time_s, "{:.1f}"), str(r.steps),
                 str(r.cto_calls), _num(r.gap, "{:.1e}"),
                 "-" if r.verified is None else ("pass" if r.verified else "[red]FAIL")]
        if simulate:
            error = None if r.sim_final_error_m is None else 100 * r.sim_final_error_m
            cells += [_num(error, "{:.2f}"),
                      "-" if r.sim_passed is None else ("pass" if r.sim_passed else "[red]FAIL")]
        table.add_row(*cells)
    return table


def _num(value: float | None, fmt: str) -> str:
    return "-" if value is None else fmt.format(value)


def _styled(status: str) -> str:
    style = STATUS_STYLE.get(status, "yellow")
    return f"[{style}]{status}[/{style}]"


class _Board:
    """The live table's state: one line per file, updated from the workers' events."""

    def __init__(self, files: tuple[str, ...], bad: list[BatchRow]) -> None:
        self.lines: dict[str, dict[str, Any]] = {
            f: {"scenario": Path(f).stem, "status": "queued", "steps": 0, "cto_calls": 0,
                "started": None, "time": None} for f in files}
        for row in bad:
            self.lines[row.file].update(status=row.status, scenario=row.scenario)

    def update(self, event: dict[str, Any]) -> None:
        line = self.lines.get(event["file"])
        if line is None:
            return
        if event["kind"] == "started":
            line.update(status="running", started=time.perf_counter())
        elif event["kind"] == "progress":
            line.update(steps=event.get("steps", 0), cto_calls=event.get("cto_calls", 0))
        elif event["kind"] == "done":
            row: BatchRow = event["row"]
            line.update(status=row.status, scenario=row.scenario, steps=row.steps,
                        cto_calls=row.cto_calls, time=row.time_s)

    def __rich__(self) -> Table:
        return self.table()

    def table(self) -> Table:
        """Scenario, status, time so far (s), steps and contact calls of each file."""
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
