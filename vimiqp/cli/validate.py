"""``vimiqp validate FILE...``: check scenario files against the `vimiqp.scenario/1` format."""

from __future__ import annotations

import logging

import click

from vimiqp.cli.common import EXIT_BAD_INPUT, EXIT_OK, reports_errors
from vimiqp.errors import VimiqpError
from vimiqp.scenario.reader import load_scenario

log = logging.getLogger(__name__)


@click.command("validate")
@click.argument("files", nargs=-1, required=True, metavar="FILE...")
@reports_errors
def validate(files: tuple[str, ...]) -> None:
    """Check each scenario FILE; print one line per file, exit 2 if any is invalid.

    Valid files go to stdout as ``ok  FILE  (name, plane, N vertices)``; each invalid
    one gives a single ``FILE:LINE: KEY: problem (got VALUE)`` line on stderr.
    """
    results = [_check(path) for path in files]
    raise SystemExit(EXIT_OK if all(results) else EXIT_BAD_INPUT)


def _check(path: str) -> bool:
    """Validate one file and print its line; True if it is valid."""
    try:
        scenario = load_scenario(path)
    except VimiqpError as exc:
        click.echo(str(exc), err=True)
        return False
    except UnicodeDecodeError:
        click.echo(f"{path}: <file>: is not UTF-8 text", err=True)
        return False
    except Exception as exc:  # a bug in a checker must still give one line, not a traceback
        log.debug("validating %s crashed", path, exc_info=True)
        click.echo(f"{path}: <internal>: the validator crashed ({type(exc).__name__}: {exc}); "
                   "please report this", err=True)
        return False
    n = len(scenario.object.vertices)
    click.echo(f"ok  {path}  ({scenario.name}, {scenario.plane}, {n} vertices)")
    return True
