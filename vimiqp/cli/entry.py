"""The ``vimiqp`` console script's first code: it answers a signal that arrives while the
command's libraries are still importing (numpy, scipy, shapely, pyomo, matplotlib: about
2 s on a slow 2-core machine) as ``reports_errors`` answers one during a command.

Before this module, a Ctrl-C in that window printed Python's KeyboardInterrupt traceback
and a SIGTERM ended the process with no line. Only the standard library and
``vimiqp.errors`` are imported here, so the window left to Python itself is its own
start-up.
"""

from __future__ import annotations

import signal
import sys

from vimiqp.errors import Terminated, raise_terminated, signal_exit


def main() -> None:
    """Import and run the command line; a Ctrl-C or SIGTERM during the import gives one
    line on stderr and the same exit status as during a command (130 or 143)."""
    signal.signal(signal.SIGTERM, raise_terminated)
    try:
        from vimiqp.cli.main import cli
    except (KeyboardInterrupt, Terminated) as exc:
        _leave(*signal_exit(exc))
    cli()


def _leave(message: str, code: int) -> None:
    print(f"vimiqp: {message}", file=sys.stderr)
    sys.exit(code)
