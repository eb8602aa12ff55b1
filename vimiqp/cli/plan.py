"""``vimiqp plan FILE``: the whole hierarchy, writing a verified plan and its pictures."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import click
from rich.live import Live
from rich.text import Text

from vimiqp.cli.common import (
    EXIT_NO_PLAN,
    SECONDS,
    SEED,
    fail,
    output_dir,
    reports_errors,
    setup_logging,
    stderr,
)
from vimiqp.planfile import Plan, PlanStats, SearchStats
from vimiqp.runs.pipeline import PlanOutcome, plan_to_folder
from vimiqp.scenario.reader import load_scenario


@click.command("plan")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--out", default=None, help="Output folder (default: outputs); writes OUT/NAME/.")
@click.option("--seed", type=SEED, default=None, help="Random seed (default: planner.seed).")
@click.option("--time-limit", type=SECONDS, default=None,
              help="Seconds for the whole plan (default: planner.time_limit).")
@click.option("--solver", default=None, help="MILP solver (default: highs).")
@click.option("--full", is_flag=True,
              help="Re-solve the whole trajectory at every edge (the paper's scheme).")
@click.option("--max-samples", type=click.IntRange(min=1), default=None,
              help="Sampled motions per roadmap edge (default: planner.max_samples).")
@click.option("--explore", is_flag=True,
              help="More effort after an exhausted plan: twice the motions per edge, and "
                   "every proposal kind (supported pivots too) at every edge.")
@click.option("--no-render", is_flag=True, help="Do not draw plan.png and plan.gif.")
@click.option("-v", "--verbose", count=True, help="Log each edge's outcome.")
@click.option("-q", "--quiet", is_flag=True, help="No progress display, warnings only.")
@reports_errors
def plan(file: str, out: str | None, seed: int | None, time_limit: float | None,
         solver: str | None, full: bool, max_samples: int | None, explore: bool,
         no_render: bool, verbose: int, quiet: bool) -> None:
    """Plan the scenario FILE and write OUT/NAME/plan.json (+ plan.png, plan.gif).

    Exit 0 when solved, 1 when there is no plan (no_path, infeasible, exhausted, timeout),
    2 on bad input."""
    started = time.perf_counter()  # the time limit counts the reading and pyomo's import too
    setup_logging(-1 if quiet else verbose)
    scenario = load_scenario(file)
    options = scenario.planner.with_overrides(seed=seed, time_limit=time_limit, solver=solver,
                                              incremental=False if full else None,
                                              max_samples=max_samples)
    options = options.explored() if explore else options
    folder = output_dir(out, scenario.name)
    outcome = _plan_with_progress(scenario, options, folder, not no_render, quiet, started)
    result = outcome.plan
    click.echo(summary(result, outcome.path, outcome.verification.passed))
    if not outcome.solved:
        fail(f"{scenario.name}: {outcome.failure}", EXIT_NO_PLAN)


def _plan_with_progress(scenario: Any, options: Any, folder: Path, render: bool,
                        quiet: bool, started: float) -> PlanOutcome:
    if quiet or not stderr.is_terminal:
        return plan_to_folder(scenario, options, folder, render, started_at=started)
    with Live(Text("planning ..."), console=stderr, transient=True) as live:
        def progress(event: dict[str, Any]) -> None:
            live.update(Text(
                f"{scenario.name}: region {event['region']}  steps {event['steps']}  "
                f"edges tried {event['edges_tried']}  contact calls {event['cto_calls']}  "
                f"{time.perf_counter() - started:.1f} s"))
        return plan_to_folder(scenario, options, folder, render, progress, started)


def summary(result: Plan, path: Path, verified: bool) -> str:
    """The few lines printed after a plan: status, time, sizes, gap, verify, path."""
    stats = result.stats
    search = stats.search or SearchStats()
    gap = None if search.final_cto is None else search.final_cto.gap
    lines = [
        f"{result.scenario}: {_verdict(result, verified)} in {stats.planning_time_s or 0:.2f} s",
        f"  steps {len(result.steps)}, region path {len(result.node_path)}, "
        f"contact calls {search.cto_calls}, final gap "
        + ("-" if gap is None else f"{gap:.2e}"),
        f"  verify: {'pass' if verified else 'FAIL'}",
        f"  plan: {path}",
    ]
    if result.status != "solved":
        lines.insert(2, "  " + _explored(stats))
    return "\n".join(lines)


def _verdict(result: Plan, verified: bool) -> str:
    """The plan's status, except that a found plan failing verification is not solved."""
    return "unverified" if result.status == "solved" and not verified else result.status


def _explored(stats: PlanStats) -> str:
    """What the search tried before giving up (issue 6: a failure says why)."""
    search = stats.search
    if search is None and stats.roadmap is None:  # infeasible: proven before the search
        return "explored: nothing (proven before the roadmap and the search)"
    if search is None:  # no_path: the roadmap alone decided
        nodes = 0 if stats.roadmap is None else stats.roadmap.nodes
        return f"explored: the roadmap only ({nodes} regions)"
    reasons = ", ".join(f"{k} {v}" for k, v in sorted(search.rejections.items())) or "none"
    return (f"explored: {search.nodes_explored} regions, "
            f"{search.edges_tried} edges, {search.samples_tried} sampled motions; "
            f"rejected: {reasons}")
