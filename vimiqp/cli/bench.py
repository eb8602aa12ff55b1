"""``vimiqp bench``: the paper's timing table, the complexity analysis (Fig. 9) and the
ablations, measured on this machine, written to OUT/bench/results.{json,md} and
OUT/bench/complexity.png."""

from __future__ import annotations

import glob
import math
from pathlib import Path
from typing import Any

import click

from vimiqp.cli.common import JOBS, SECONDS, reports_errors, setup_logging, stdout
from vimiqp.fileio import write_json_atomic, write_text_atomic
from vimiqp.runs.bench import BenchSettings, machine_info, main_jobs, run_bench

MAX_REPEAT = 1000  # runs per scenario
MAX_GOALS = 1000  # intermediate goals of the complexity analysis


@click.command("bench")
@click.argument("files", nargs=-1, metavar="[FILE...]")
@click.option("--repeat", type=click.IntRange(1, MAX_REPEAT), default=3, show_default=True,
              help="Runs per scenario, with seeds 0..N-1.")
@click.option("--out", default="outputs", show_default=True,
              help="Output folder: OUT/bench/results.{json,md}, OUT/bench/complexity.png.")
@click.option("--time-limit", type=SECONDS, default=40.0,
              show_default=True, help="Seconds for each plan.")
@click.option("--jobs", "-j", type=JOBS, default=2, show_default=True,
              help="Worker processes.")
@click.option("--goals", type=click.IntRange(2, MAX_GOALS), default=8, show_default=True,
              help="Intermediate goals of the complexity analysis.")
@click.option("--skip-complexity", is_flag=True, help="No complexity analysis.")
@click.option("--skip-ablations", is_flag=True, help="No ablations.")
@click.option("-q", "--quiet", is_flag=True, help="No line per finished run.")
@reports_errors
def bench(files: tuple[str, ...], repeat: int, out: str, time_limit: float, jobs: int,
          goals: int, skip_complexity: bool, skip_ablations: bool, quiet: bool) -> None:
    """Benchmark every paper scenario (default: scenarios/*.yaml) against the paper's
    reported times, with the complexity analysis on the corridor and the ablations.

    Timeouts and failures are part of the results (success rate), never dropped; the
    exit status is 0 whenever the benchmark itself ran."""
    setup_logging(-1 if quiet else 0)
    chosen = tuple(files) or tuple(sorted(glob.glob("scenarios/*.yaml")))
    if not chosen:
        raise click.UsageError("no scenario files (run from the repository or name FILEs)")
    settings = BenchSettings(files=chosen, out=out, repeat=repeat, time_limit=time_limit,
                             jobs=jobs, complexity=not skip_complexity,
                             ablations=not skip_ablations, goals=goals)
    _print_machine(machine_info())
    _print_budget(settings)
    result = run_bench(settings, None if quiet else _on_event)
    folder = Path(out) / "bench"
    from vimiqp.render.complexity import draw_complexity  # matplotlib lazily
    from vimiqp.runs.report import results_markdown

    markdown = results_markdown(result)
    paths = [write_json_atomic(result.as_dict(), folder / "results.json"),
             write_text_atomic(markdown, folder / "results.md")]
    if result.complexity.get("points"):
        paths.append(draw_complexity(result.complexity, folder / "complexity.png"))
    stdout.print(markdown, markup=False, highlight=False, soft_wrap=True)
    stdout.print("wrote " + ", ".join(str(p) for p in paths), markup=False, highlight=False)


def _print_machine(machine: dict[str, Any]) -> None:
    for key in ("cores", "cpu", "os", "python", "highs", "pyomo", "numpy", "shapely"):
        stdout.print(f"{key:8s} {machine[key]}", markup=False, highlight=False)


def _print_budget(settings: BenchSettings) -> None:
    """The worst case: every plan runs to its limit (the complexity goals come after)."""
    runs = len(main_jobs(settings)) + (settings.goals if settings.complexity else 0)
    worst = math.ceil(runs / settings.jobs) * settings.time_limit / 60
    stdout.print(f"budget: {runs} plans, {settings.time_limit:g} s limit each, "
                 f"{settings.jobs} workers: at most about {worst:.0f} min of planning",
                 markup=False, highlight=False)


def _on_event(event: dict[str, Any]) -> None:
    if event.get("kind") != "done":
        return
    row = event["row"]
    time_s = "-" if row.time_s is None else f"{row.time_s:.1f} s"
    verified = "" if row.status != "solved" else (" verified" if row.verified else " NOT verified")
    click.echo(f"done {row.plan or row.file}: {row.status}{verified}, {time_s}, "
               f"{row.cto_calls} contact calls", err=True)
