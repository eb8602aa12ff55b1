"""``vimiqp bench``: the paper's timing table, the complexity analysis (Fig. 9) and the
ablations, measured on this machine, written to OUT/bench/results.{json,md} and
OUT/bench/complexity.png; with ``--suite generated``, the generated suite's table by task
class instead (OUT/suite-generated/results.{json,md}, ``vimiqp.runs.generated``)."""

from __future__ import annotations

import glob
import math
from pathlib import Path
from typing import Any

import click

from vimiqp.cli.common import JOBS, SECONDS, reports_errors, setup_logging, stdout
from vimiqp.fileio import write_json_atomic, write_text_atomic
from vimiqp.runs.bench import BenchSettings, machine_info, main_jobs, run_bench
from vimiqp.runs.generated import SUITE_FOLDER, SuiteSettings, run_suite, suite_markdown

MAX_REPEAT = 1000  # runs per scenario
MAX_GOALS = 1000  # intermediate goals of the complexity analysis
DEFAULTS = {"paper": (3, 40.0), "suite": (1, 60.0)}  # (--repeat, --time-limit)


@click.command("bench")
@click.argument("files", nargs=-1, metavar="[FILE...]")
@click.option("--suite", type=click.Choice(sorted(SUITE_FOLDER)), default=None,
              help="Run a generated suite instead (every file of scenarios/generated/) and "
                   "write its table by task class: OUT/suite-NAME/results.{json,md}.")
@click.option("--repeat", type=click.IntRange(1, MAX_REPEAT), default=None,
              help="Runs per scenario, with seeds 0..N-1 [default: 3; 1 with --suite].")
@click.option("--out", default="outputs", show_default=True,
              help="Output folder: OUT/bench/results.{json,md}, OUT/bench/complexity.png.")
@click.option("--time-limit", type=SECONDS, default=None,
              help="Seconds for each plan [default: 40; 60 with --suite].")
@click.option("--jobs", "-j", type=JOBS, default=2, show_default=True,
              help="Worker processes.")
@click.option("--goals", type=click.IntRange(2, MAX_GOALS), default=8, show_default=True,
              help="Intermediate goals of the complexity analysis.")
@click.option("--skip-complexity", is_flag=True, help="No complexity analysis.")
@click.option("--skip-ablations", is_flag=True, help="No ablations.")
@click.option("-q", "--quiet", is_flag=True, help="No line per finished run.")
@reports_errors
def bench(files: tuple[str, ...], suite: str | None, repeat: int | None, out: str,
          time_limit: float | None, jobs: int, goals: int, skip_complexity: bool,
          skip_ablations: bool, quiet: bool) -> None:
    """Benchmark every paper scenario (default: scenarios/*.yaml) against the paper's
    reported times, with the complexity analysis on the corridor and the ablations.

    Timeouts and failures are part of the results (success rate), never dropped; the
    exit status is 0 whenever the benchmark itself ran."""
    setup_logging(-1 if quiet else 0)
    default_repeat, default_limit = DEFAULTS["suite" if suite else "paper"]
    repeat = default_repeat if repeat is None else repeat
    time_limit = default_limit if time_limit is None else time_limit
    if suite is not None:
        _bench_suite(suite, files, repeat, out, time_limit, jobs, quiet)
        return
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


def _bench_suite(suite: str, files: tuple[str, ...], repeat: int, out: str,
                 time_limit: float, jobs: int, quiet: bool) -> None:
    """``--suite NAME``: every task of the suite (or the FILEs given), table by class."""
    chosen = tuple(files) or tuple(sorted(glob.glob(f"{SUITE_FOLDER[suite]}/*.yaml")))
    if not chosen:
        raise click.UsageError(f"no scenario files in {SUITE_FOLDER[suite]}/ (run from the "
                               "repository or name FILEs)")
    settings = SuiteSettings(files=chosen, suite=suite, out=out, seeds=tuple(range(repeat)),
                             time_limit=time_limit, jobs=jobs)
    _print_machine(machine_info())
    _print_worst_case(len(chosen) * repeat, time_limit, jobs)
    result = run_suite(settings, None if quiet else _on_event)
    markdown = suite_markdown(result)
    paths = [write_json_atomic(result.as_dict(), settings.folder / "results.json"),
             write_text_atomic(markdown, settings.folder / "results.md")]
    stdout.print(markdown, markup=False, highlight=False, soft_wrap=True)
    stdout.print("wrote " + ", ".join(str(p) for p in paths), markup=False, highlight=False)


def _print_machine(machine: dict[str, Any]) -> None:
    for key in ("cores", "cpu", "os", "python", "highs", "pyomo", "numpy", "shapely"):
        stdout.print(f"{key:8s} {machine[key]}", markup=False, highlight=False)


def _print_budget(settings: BenchSettings) -> None:
    """The worst case: every plan runs to its limit (the complexity goals come after)."""
    runs = len(main_jobs(settings)) + (settings.goals if settings.complexity else 0)
    _print_worst_case(runs, settings.time_limit, settings.jobs)


def _print_worst_case(runs: int, time_limit: float, jobs: int) -> None:
    worst = math.ceil(runs / jobs) * time_limit / 60
    stdout.print(f"budget: {runs} plans, {time_limit:g} s limit each, {jobs} workers: at "
                 f"most about {worst:.0f} min of planning", markup=False, highlight=False)


def _on_event(event: dict[str, Any]) -> None:
    if event.get("kind") != "done":
        return
    row = event["row"]
    time_s = "-" if row.time_s is None else f"{row.time_s:.1f} s"
    verified = "" if row.status != "solved" else (" verified" if row.verified else " NOT verified")
    click.echo(f"done {row.plan or row.file}: {row.status}{verified}, {time_s}, "
               f"{row.cto_calls} contact calls", err=True)
