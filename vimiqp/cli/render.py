"""``vimiqp render PLAN.json``: redraw ``plan.png`` and ``plan.gif`` from a plan file alone."""

from __future__ import annotations

from pathlib import Path

import click

from vimiqp.cli.common import reports_errors, setup_logging
from vimiqp.planfile import read_plan


@click.command("render")
@click.argument("plan_file", metavar="PLAN.json", type=click.Path(path_type=Path))
@click.option("--out", "out", type=click.Path(file_okay=False, path_type=Path), default=None,
              help="Folder for plan.png and plan.gif (default: next to the plan file).")
@click.option("--fps", type=click.IntRange(1, 60), default=15, show_default=True,
              help="Animation frames per second of plan time.")
@click.option("-v", "--verbose", count=True, help="More log output (debug).")
@click.option("-q", "--quiet", is_flag=True, help="Warnings only.")
@reports_errors
def render(plan_file: Path, out: Path | None, fps: int, verbose: int, quiet: bool) -> None:
    """Draw the storyboard PNG and the GIF animation of a plan file."""
    setup_logging(-1 if quiet else verbose)
    from vimiqp.render.animation import draw_animation  # matplotlib only when drawing
    from vimiqp.render.plan import draw_storyboard

    plan = read_plan(plan_file)
    folder = out if out is not None else plan_file.parent
    for written in (draw_storyboard(plan, folder / "plan.png"),
                    draw_animation(plan, folder / "plan.gif", fps=fps)):
        click.echo(str(written))
