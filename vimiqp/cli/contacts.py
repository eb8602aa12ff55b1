"""``vimiqp contacts FILE MOTION``: the contact level alone, on an object motion the user
already knows (no roadmap search): where the fingers touch and push, and with what forces."""

from __future__ import annotations

import math
from pathlib import Path

import click
import numpy as np

from vimiqp.cli.common import EXIT_NO_PLAN, SECONDS, fail, output_dir, reports_errors, setup_logging
from vimiqp.cli.plan import summary
from vimiqp.errors import MotionFileError
from vimiqp.runs.pipeline import finish_plan
from vimiqp.scenario import Scenario
from vimiqp.scenario.checks import MAX_ANGLE
from vimiqp.scenario.reader import load_scenario

POSE_TOLERANCE = 1e-6  # metres / radians: the last row "is" the goal pose
MAX_MOTION_ROWS = 10_000  # poses in one motion file (each is a knot of the contact MILPs)
MAX_THETA = math.radians(MAX_ANGLE)  # radians, as for a scenario's poses


@click.command("contacts")
@click.argument("file", type=click.Path(dir_okay=False))
@click.argument("motion", type=click.Path(exists=True, dir_okay=False))
@click.option("--out", default=None, help="Output folder (default: outputs); writes OUT/NAME/.")
@click.option("--time-limit", type=SECONDS, default=None,
              help="Seconds for all contact optimisations (default: planner.time_limit).")
@click.option("--no-cost", is_flag=True, help="Skip the final cost J; feasibility only.")
@click.option("--no-render", is_flag=True, help="Do not draw plan.png and plan.gif.")
@click.option("-v", "--verbose", count=True, help="Log each contact optimisation.")
@click.option("-q", "--quiet", is_flag=True, help="Warnings only.")
@reports_errors
def contacts(file: str, motion: str, out: str | None, time_limit: float | None,
             no_cost: bool, no_render: bool, verbose: int, quiet: bool) -> None:
    """Find contacts for the object motion MOTION in scenario FILE; write OUT/NAME/plan.json.

    MOTION is a CSV file of poses x,y,theta (metres, radians, world frame), one per row and
    planner.dt apart: the poses after the scenario's start pose (a row equal to it is a
    step at rest), the last one the goal; a header row and '#' comments are allowed; a
    blank line ends a leg (a leg is checked as the planner checks one sampled motion).
    Exit 0 when every leg has contacts, 1 when one has none, 2 on bad input."""
    from vimiqp.search.forward import plan_contacts  # pyomo loads only when planning

    setup_logging(-1 if quiet else verbose)
    scenario = load_scenario(file)
    legs = read_motion(Path(motion), scenario)
    options = scenario.planner.with_overrides(time_limit=time_limit)
    folder = output_dir(out, scenario.name)  # writable before any contact optimisation
    result = plan_contacts(scenario, legs, options, final_cost=not no_cost)
    outcome = finish_plan(result, scenario, folder, not no_render)
    click.echo(summary(result, outcome.path, outcome.verification.passed))
    if not outcome.solved:
        fail(f"{scenario.name}: {outcome.failure}", EXIT_NO_PLAN)


def read_motion(path: Path, scenario: Scenario) -> list[np.ndarray]:
    """The legs of a motion file (see ``contacts``); raises MotionFileError."""
    legs: list[np.ndarray] = []
    rows: list[list[float]] = []
    for number, line in enumerate(_motion_text(path).splitlines(), start=1):
        text = line.split("#", 1)[0].strip()
        if not text:
            if rows and not line.strip():
                legs.append(np.array(rows))
                rows = []
            continue
        try:
            rows.append([float(v) for v in text.split(",")])
        except ValueError:
            if rows or legs:
                raise MotionFileError(f"{path}:{number}: not three numbers: {text!r}") \
                    from None
            continue  # a header row
        if len(rows[-1]) != 3:
            raise MotionFileError(f"{path}:{number}: expected x,y,theta (got {text[:80]!r})")
        _check_row(rows[-1], f"{path}:{number}", scenario)
        if sum(map(len, legs)) + len(rows) > MAX_MOTION_ROWS:
            raise MotionFileError(f"{path}:{number}: expected at most {MAX_MOTION_ROWS} poses")
    if rows:
        legs.append(np.array(rows))
    return _anchored(legs, path, scenario)


def _motion_text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise MotionFileError(f"{path}: expected UTF-8 text (got the byte "
                              f"0x{exc.object[exc.start]:02x} at offset {exc.start})") from None


def _check_row(row: list[float], where: str, scenario: Scenario) -> None:
    """A pose must be finite, inside the boundary's bounding box, its angle within
    +-MAX_THETA radians."""
    x, y, theta = row
    xs, ys = zip(*scenario.environment.boundary, strict=True)
    if not all(math.isfinite(v) for v in row):
        raise MotionFileError(f"{where}: expected finite numbers x,y,theta (got {row})")
    if not (min(xs) <= x <= max(xs) and min(ys) <= y <= max(ys)):
        raise MotionFileError(f"{where}: expected x in [{min(xs):g}, {max(xs):g}] and y in "
                              f"[{min(ys):g}, {max(ys):g}], the world's bounds (got {row})")
    if abs(theta) > MAX_THETA:
        raise MotionFileError(f"{where}: expected theta within +-{MAX_THETA:.4g} rad "
                              f"(got {theta:g})")


def _anchored(legs: list[np.ndarray], path: Path, scenario: Scenario) -> list[np.ndarray]:
    """The motion must end at the goal (plan-format rule 1)."""
    goal = np.array(scenario.goal.as_tuple())
    if not legs or np.max(np.abs(legs[-1][-1] - goal)) > POSE_TOLERANCE:
        found = f"ends at {_pose_text(legs[-1][-1])}" if legs else "has no poses"
        raise MotionFileError(f"{path}: the motion must end at the goal pose "
                              f"{_pose_text(goal)} (x, y in m, theta in rad; it {found})")
    return legs


def _pose_text(pose: np.ndarray) -> str:
    """``(x, y, theta)`` as plain numbers (6 significant digits), not numpy reprs."""
    return "(" + ", ".join(f"{float(v):.6g}" for v in pose) + ")"
