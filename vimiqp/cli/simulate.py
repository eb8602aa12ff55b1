"""``vimiqp simulate PLAN.json``: execute a plan open-loop in MuJoCo and report how far the
object ends from the goal (docs/simulation.md).

Exit 0 when the object ends within the tolerances, 1 when it does not, 2 on bad input
(a malformed plan, scenario or option, or a plan without steps).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import click

from vimiqp.cli.common import (
    EXIT_NO_PLAN,
    fail,
    reports_errors,
    setup_logging,
    stdout,
    writable_folder,
)
from vimiqp.errors import OptionsError, OutputError, ScenarioError
from vimiqp.planfile import read_plan
from vimiqp.runs.simulation import SIMULATION_FILES, simulate_to_folder
from vimiqp.scenario.reader import load_scenario
from vimiqp.simulate.options import SimulationOptions
from vimiqp.simulate.result import Simulation


@click.command("simulate")
@click.argument("plan_file", metavar="PLAN.json", type=click.Path(path_type=Path))
@click.option("--scenario", "scenario_file", type=click.Path(path_type=Path), default=None,
              help="Take the finger force limit (fingers.max_force) from this scenario "
                   "(default: the plan file's, else 10 N).")
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Folder for simulation.json and simulation.gif (default: the plan's).")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
@click.option("--no-render", is_flag=True, help="Do not draw simulation.gif.")
@click.option("--set", "settings", multiple=True, metavar="NAME=VALUE",
              help="A simulation option, e.g. --set kp=1000 (repeatable; docs/simulation.md; "
                   "solimp takes five numbers joined by commas).")
@click.option("-v", "--verbose", count=True, help="More log output (debug).")
@click.option("-q", "--quiet", is_flag=True, help="Warnings only.")
@reports_errors
def simulate(plan_file: Path, scenario_file: Path | None, out: Path | None, as_json: bool,
             no_render: bool, settings: tuple[str, ...], verbose: int, quiet: bool) -> None:
    """Run PLAN.json in MuJoCo, knot by knot at the plan's dt, and report the final error,
    the worst tracking error and the first step that diverges; write simulation.json (and
    simulation.gif beside plan.gif)."""
    setup_logging(-1 if quiet else verbose)
    options = parse_settings(settings)
    plan = read_plan(plan_file)
    scenario = load_scenario(scenario_file) if scenario_file is not None else None
    if scenario is not None and scenario.name != plan.scenario:
        raise ScenarioError(str(scenario_file), "name",
                            f"{scenario.name!r} is not the plan's scenario {plan.scenario!r}")
    folder = out if out is not None else plan_file.parent
    writable_folder(folder)
    for name in SIMULATION_FILES:
        if (folder / name).is_dir():
            raise OutputError(f"{folder / name}: is a folder (expected a file or nothing)")
    result = simulate_to_folder(plan, options, folder, not no_render, scenario)
    if as_json:
        click.echo(json.dumps(result.summary(), indent=1))
    else:
        stdout.print(summary(result, folder), markup=False, highlight=False, soft_wrap=True)
    if not result.passed:
        fail(f"{plan_file}: the simulated object misses the goal: {verdict(result)}",
             EXIT_NO_PLAN)


def parse_settings(settings: tuple[str, ...]) -> SimulationOptions:
    """``NAME=VALUE`` pairs as SimulationOptions (OptionsError names a bad one)."""
    changes: dict[str, object] = {}
    for item in settings:
        name, sep, text = item.partition("=")
        name = name.strip().replace("-", "_")
        if not sep or not name:
            raise OptionsError(f"--set {item!r}: expected NAME=VALUE")
        try:
            values = tuple(float(v) for v in text.split(","))
        except ValueError:
            raise OptionsError(f"simulation.{name}: expected a number (got {text!r})") from None
        changes[name] = values if len(values) > 1 else values[0]
    return SimulationOptions().with_overrides(**changes)


def verdict(result: Simulation) -> str:
    """Final error against the tolerances, in one phrase."""
    o = result.options
    if not math.isfinite(result.final_position_error):
        return f"the simulation stopped at step {result.diverged_step} (not finite)"
    return (f"final error {100 * result.final_position_error:.2f} cm, "
            f"{result.final_angle_error_deg:.2f} deg (tolerances "
            f"{100 * o.position_tolerance:g} cm, {o.angle_tolerance_deg:g} deg)")


def summary(result: Simulation, folder: Path) -> str:
    """The lines printed after a simulation."""
    def step(value: int | None) -> str:
        return "never" if value is None else f"step {value}"

    lines = [
        f"{result.scenario}: {'pass' if result.passed else 'FAIL'}: {verdict(result)}",
        f"  worst tracking error {100 * result.worst_tracking_error:.2f} cm at step "
        f"{result.worst_tracking_step}; beyond {100 * result.options.track_threshold:g} cm: "
        f"{step(result.first_divergence_step)}",
        f"  dropped: {step(result.dropped_step)}; left the world: "
        f"{step(result.left_world_step)}",
        f"  finger force limit {result.max_force:g} N ({result.max_force_source}); "
        f"{result.simulator_steps} steps of {1000 * result.options.timestep:g} ms in "
        f"{result.wall_time_s:.2f} s for a {result.plan_duration_s:.2f} s plan",
    ]
    if result.diagnosis:
        lines.append(f"  {result.diagnosis}")
    lines.append(f"  simulation: {folder / 'simulation.json'}")
    return "\n".join(lines)
