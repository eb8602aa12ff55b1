"""What every subcommand shares: logging set-up, error reporting, exit codes, output paths."""

from __future__ import annotations

import functools
import logging
import signal
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import click
from rich.console import Console
from rich.logging import RichHandler

from vimiqp.errors import PlanFileError, ScenarioError, SolverError, VimiqpError

EXIT_OK = 0
EXIT_NO_PLAN = 1  # also: verification failed
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130

F = TypeVar("F", bound=Callable[..., Any])

stdout = Console()
stderr = Console(stderr=True)


def setup_logging(verbosity: int) -> None:
    """-q -> warnings only, default -> info, -v -> debug; always on stderr."""
    level = {-1: logging.WARNING, 0: logging.INFO}.get(verbosity, logging.DEBUG)
    handler = RichHandler(console=stderr, show_path=False, show_time=False)
    logging.basicConfig(level=level, handlers=[handler], format="%(message)s", force=True)
    for noisy in ("pyomo", "matplotlib", "PIL"):
        logging.getLogger(noisy).setLevel(logging.ERROR)


def fail(message: str, code: int) -> None:
    """Print one line on stderr and exit with ``code``."""
    click.echo(f"vimiqp: {message}", err=True)
    sys.exit(code)


def reports_errors(func: F) -> F:
    """Turn vimiqp's typed errors into one line on stderr and an exit status."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        interrupted = _watch_interrupts()
        try:
            return func(*args, **kwargs)
        except (ScenarioError, PlanFileError) as exc:
            fail(str(exc), EXIT_BAD_INPUT)
        except SolverError as exc:
            # A Ctrl-C that lands inside HiGHS can surface as a solver error instead.
            fail("interrupted" if interrupted.is_set() else f"solver: {exc}",
                 EXIT_INTERRUPTED if interrupted.is_set() else EXIT_BAD_INPUT)
        except VimiqpError as exc:
            fail(str(exc), EXIT_BAD_INPUT)
        except KeyboardInterrupt:
            fail("interrupted", EXIT_INTERRUPTED)

    return wrapper  # type: ignore[return-value]


def _watch_interrupts() -> threading.Event:
    """Note every SIGINT (then raise KeyboardInterrupt as usual): the command's edge is
    the one place that may hold this process-wide fact."""
    seen = threading.Event()
    if threading.current_thread() is not threading.main_thread():
        return seen

    def on_sigint(signum: int, frame: Any) -> None:
        seen.set()
        signal.default_int_handler(signum, frame)

    signal.signal(signal.SIGINT, on_sigint)
    return seen


def output_dir(out: str | None, scenario_name: str) -> Path:
    """Where a scenario's files go: ``OUT/NAME`` (default ``outputs/NAME``)."""
    path = Path(out or "outputs") / scenario_name
    path.mkdir(parents=True, exist_ok=True)
    return path
