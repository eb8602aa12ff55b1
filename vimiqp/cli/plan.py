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
    PLAN_FILES,
    SECONDS,
    SEED,
    fail,
    output_dir,
    reports_errors,
    setup_logging,
    stderr,
)
from vimiqp.planfile import FinalCto, Plan, PlanStats, SearchStats, SimulationStats
from vimiqp.runs.pipeline import PlanOutcome, plan_to_folder
from vimiqp.runs.simulation import SIMULATION_FILES
from vimiqp.scenario.reader import load_scenario
from vimiqp.simulate.options import SimulationOptions


@click.command("plan")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--out", default=None, help="Output folder (default: outputs); writes OUT/NAME/.")
@click.option("--seed", type=SEED, default=None, help="Random seed (default: planner.seed).")
@click.option("--time-limit", type=SECONDS, default=None,
              help="Seconds for the whole plan (default: planner.time_limit).")
@click.option("--solver", default=None,
              help="MILP solver: highs (default), highs-pyomo (HiGHS through pyomo), or any "
                   "other Pyomo solver name (gurobi, cplex, scip, cbc).")
@click.option("--full", is_flag=True,
              help="Re-solve the whole trajectory at every edge (the paper's scheme).")
@click.option("--max-samples", type=click.IntRange(min=1), default=None,
              help="Sampled motions per roadmap edge (default: planner.max_samples).")
@click.option("--explore", is_flag=True,
              help="More effort after an exhausted plan: twice the motions per edge, "
                   "no edge given up early, and every proposal kind (supported pivots "
                   "too) at every edge.")
@click.option("--bound", "bound_steps", type=click.IntRange(min=1, max=1000), default=None,
              metavar="STEPS",
              help="Also prove a lower bound on the plan's cost J (and so its gap) from "
                   "blocks of STEPS steps (default: planner.plan_cost_bound_steps). Slow "
                   "(0.5-6 minutes on the paper's plans with 10) and inside the time limit: "
                   "a bound the clock ends makes the plan a timeout, so raise --time-limit.")
@click.option("--no-render", is_flag=True, help="Do not draw plan.png and plan.gif.")
@click.option("--simulate", is_flag=True,
              help="Also run a solved plan in MuJoCo: stats.simulation, simulation.json and "
                   "simulation.gif (docs/simulation.md); the exit status stays the plan's.")
@click.option("-v", "--verbose", count=True, help="Log each edge's outcome.")
@click.option("-q", "--quiet", is_flag=True, help="No progress display, warnings only.")
@reports_errors
def plan(file: str, out: str | None, seed: int | None, time_limit: float | None,
         solver: str | None, full: bool, max_samples: int | None, explore: bool,
         bound_steps: int | None, no_render: bool, simulate: bool, verbose: int,
         quiet: bool) -> None:
    """Plan the scenario FILE and write OUT/NAME/plan.json (+ plan.png, plan.gif).

    Exit 0 when solved, 1 when there is no plan (no_path, infeasible, exhausted, timeout),
    2 on bad input."""
    started = time.perf_counter()  # the time limit counts the reading and pyomo's import too
    setup_logging(-1 if quiet else verbose)
    scenario = load_scenario(file)
    options = scenario.planner.with_overrides(seed=seed, time_limit=time_limit, solver=solver,
                                              incremental=False if full else None,
                                              max_samples=max_samples,
                                              plan_cost_bound_steps=bound_steps)
    options = options.explored() if explore else options
    folder = output_dir(out, scenario.name, PLAN_FILES + (SIMULATION_FILES if simulate else ()))
    sim_options = SimulationOptions() if simulate else None
    outcome = _plan_with_progress(scenario, options, folder, not no_render, quiet, started,
                                  sim_options)
    result = outcome.plan
    click.echo(summary(result, outcome.path, outcome.verification.passed))
    if result.stats.simulation is not None:
        click.echo(simulation_line(result.stats.simulation))
    if not outcome.solved:
        fail(f"{scenario.name}: {outcome.failure}", EXIT_NO_PLAN)


def _plan_with_progress(scenario: Any, options: Any, folder: Path, render: bool,
                        quiet: bool, started: float,
                        simulate: SimulationOptions | None = None) -> PlanOutcome:
    if quiet or not stderr.is_terminal:
        return plan_to_folder(scenario, options, folder, render, started_at=started,
                              simulate=simulate)
    with Live(Text("planning ..."), console=stderr, transient=True) as live:
        def progress(event: dict[str, Any]) -> None:
            live.update(Text(
                f"{scenario.name}: region {event['region']}  steps {event['steps']}  "
                f"edges tried {event['edges_tried']}  contact calls {event['cto_calls']}  "
                f"{time.perf_counter() - started:.1f} s"))
        return plan_to_folder(scenario, options, folder, render, progress, started, simulate)


def _cost(final: FinalCto | None) -> str:
    """The whole plan's cost J, and J as the search left it (issue #16)."""
    if final is None or not final.whole_plan or final.objective is None:
        return ""
    return f", cost J {final.objective:.6g} over the plan ({final.start_objective:.6g} " \
        "as searched)"


def summary(result: Plan, path: Path, verified: bool) -> str:
    """The few lines printed after a plan: status, time, sizes, gap, verify, path."""
    stats = result.stats
    search = stats.search or SearchStats()
    gap = None if search.final_cto is None else search.final_cto.gap
    lines = [
        f"{result.scenario}: {_verdict(result, verified)} in {stats.planning_time_s or 0:.2f} s",
        f"  steps {len(result.steps)}, region path {len(result.node_path)}, "
        f"contact calls {search.cto_calls}, final gap "
        + ("-" if gap is None else f"{gap:.2e}") + _cost(search.final_cto),
        f"  verify: {'pass' if verified else 'FAIL'}"
        + ("" if result.steps else " (the plan has no steps: only its file was checked)"),
        f"  plan: {path}",
    ]
    if result.status != "solved":
        lines.insert(2, "  " + _explored(stats))
    return "\n".join(lines)


def simulation_line(sim: SimulationStats) -> str:
    """The ``--simulate`` line: pass or fail, final error, worst tracking error (cm, deg)."""
    if sim.final_position_error_m is None or sim.final_angle_error_deg is None:
        return f"  simulate: FAIL ({sim.diagnosis or 'did not finish'})"
    worst = sim.worst_tracking_error_m or 0.0
    return (f"  simulate: {'pass' if sim.passed else 'FAIL'}, final error "
            f"{100 * sim.final_position_error_m:.2f} cm, {sim.final_angle_error_deg:.2f} deg; "
            f"worst tracking {100 * worst:.2f} cm at step {sim.worst_tracking_step}")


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
