"""``vimiqp plan FILE``: the whole hierarchy, writing a verified plan and its pictures."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path
from typing import Any

import click
import numpy as np
from rich.live import Live
from rich.text import Text

from vimiqp.cli.common import EXIT_NO_PLAN, fail, output_dir, reports_errors, setup_logging, stderr
from vimiqp.planfile import Plan, write_plan
from vimiqp.planner import plan as run_planner
from vimiqp.scenario import load_scenario
from vimiqp.verify import verify_plan


@click.command("plan")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--out", default=None, help="Output folder (default: outputs); writes OUT/NAME/.")
@click.option("--seed", type=int, default=None, help="Random seed (default: planner.seed).")
@click.option("--time-limit", type=click.FloatRange(min=0, min_open=True), default=None,
              help="Seconds for the whole plan (default: planner.time_limit).")
@click.option("--solver", default=None, help="MILP solver (default: highs).")
@click.option("--full", is_flag=True,
              help="Re-solve the whole trajectory at every edge (the paper's scheme).")
@click.option("--no-render", is_flag=True, help="Do not draw plan.png and plan.gif.")
@click.option("-v", "--verbose", count=True, help="Log each edge's outcome.")
@click.option("-q", "--quiet", is_flag=True, help="No progress display, warnings only.")
@reports_errors
def plan(file: str, out: str | None, seed: int | None, time_limit: float | None,
         solver: str | None, full: bool, no_render: bool, verbose: int, quiet: bool) -> None:
    """Plan the scenario FILE and write OUT/NAME/plan.json (+ plan.png, plan.gif).

    Exit 0 when solved, 1 when there is no plan, 2 on bad input."""
    setup_logging(-1 if quiet else verbose)
    scenario = load_scenario(file)
    options = scenario.planner.with_overrides(seed=seed, time_limit=time_limit, solver=solver,
                                              incremental=False if full else None)
    result = _plan_with_progress(scenario, options, quiet)
    verification = verify_plan(result, scenario)
    result = dataclasses.replace(result, stats=result.stats | {
        "verification": verification.as_dict()})
    folder = output_dir(out, scenario.name)
    path = write_plan(result, folder / "plan.json")
    if not no_render:
        _render(result, folder)
    click.echo(_summary(result, path, verification.passed))
    if result.status != "solved":
        fail(f"{scenario.name}: {result.status}: {result.message}", EXIT_NO_PLAN)


def _plan_with_progress(scenario: Any, options: Any, quiet: bool) -> Plan:
    rng = np.random.default_rng(options.seed)
    if quiet or not stderr.is_terminal:
        return run_planner(scenario, options, rng)
    started = time.perf_counter()
    with Live(Text("planning ..."), console=stderr, transient=True) as live:
        def progress(event: dict[str, Any]) -> None:
            live.update(Text(
                f"{scenario.name}: region {event['region']}  steps {event['steps']}  "
                f"edges tried {event['edges_tried']}  contact calls {event['cto_calls']}  "
                f"{time.perf_counter() - started:.1f} s"))
        return run_planner(scenario, options, rng, progress)


def _render(result: Plan, folder: Path) -> None:
    from vimiqp.render.animation import draw_animation  # matplotlib only when drawing
    from vimiqp.render.plan import draw_storyboard

    draw_storyboard(result, folder / "plan.png")
    draw_animation(result, folder / "plan.gif")


def _summary(result: Plan, path: Path, verified: bool) -> str:
    s = result.stats
    final = s.get("final_cto") or {}
    gap = final.get("gap")
    lines = [
        f"{result.scenario}: {result.status} in {s.get('planning_time_s', 0):.2f} s",
        f"  steps {len(result.steps)}, region path {len(result.node_path)}, "
        f"contact calls {s.get('cto_calls', 0)}, final gap "
        + ("-" if gap is None else f"{gap:.2e}"),
        f"  verify: {'pass' if verified else 'FAIL'}",
        f"  plan: {path}",
    ]
    return "\n".join(lines)
