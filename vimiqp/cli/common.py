"""What every subcommand shares: logging set-up, error reporting, exit codes, output paths."""

from __future__ import annotations

import contextlib
import functools
import logging
import math
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import click
from rich.console import Console
from rich.logging import RichHandler

from vimiqp.errors import (
    SIGNAL_EXITS,
    OutputError,
    SolverError,
    Terminated,
    VimiqpError,
    raise_terminated,
    signal_exit,
    signal_number,
)
from vimiqp.options import MAX_SEED, MAX_TIME_LIMIT

EXIT_OK = 0
EXIT_NO_PLAN = 1  # also: verification failed
EXIT_BAD_INPUT = 2

F = TypeVar("F", bound=Callable[..., Any])
PLAN_FILES = ("plan.json", "plan.png", "plan.gif")  # what plan and contacts write in OUT/NAME


class Seconds(click.FloatRange):
    """A time limit: a number of seconds in (0, MAX_TIME_LIMIT]; NaN and inf are refused."""

    name = "seconds"

    def __init__(self) -> None:
        super().__init__(min=0, max=MAX_TIME_LIMIT, min_open=True)

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> Any:
        seconds = super().convert(value, param, ctx)
        if math.isnan(seconds):
            self.fail(f"{value!r} is not a number of seconds", param, ctx)
        return seconds


SECONDS = Seconds()
SEED = click.IntRange(0, MAX_SEED)
JOBS = click.IntRange(1, 256)  # worker processes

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
        with _watching_interrupts() as signalled:
            return _reported(func, signalled, *args, **kwargs)

    return wrapper  # type: ignore[return-value]


@dataclass
class _Signalled:
    """The last SIGINT or SIGTERM the running command received, if any."""

    number: int | None = None


def _reported(func: Callable[..., Any], signalled: _Signalled, *args: Any,
              **kwargs: Any) -> Any:
    """``func(*args, **kwargs)``, its typed errors turned into one line and a status."""
    try:
        return func(*args, **kwargs)
    except (KeyboardInterrupt, Terminated) as exc:
        fail(*signal_exit(exc))
    except Exception as exc:
        # A signal that lands inside native code can surface as another exception: HiGHS's
        # "Solve error", or the ImportError pybind11 makes of a KeyboardInterrupt raised
        # while it initialises a module (seen in CI, session 20, for scipy's HiGHS). Once
        # a signal has come, that is the signal's line and status, not a traceback.
        if signalled.number is not None:
            fail(*SIGNAL_EXITS[signalled.number])
        _fail_with(exc)


def _fail_with(exc: Exception) -> None:
    """One line and a status for vimiqp's typed errors and unwritable files; any other
    exception is raised again (a bug: its traceback is what a report needs)."""
    if isinstance(exc, SolverError):
        fail(f"solver: {exc}", EXIT_BAD_INPUT)
    if isinstance(exc, VimiqpError):  # ScenarioError, PlanFileError and the rest
        fail(str(exc), EXIT_BAD_INPUT)
    if isinstance(exc, OSError):  # a file vimiqp writes: the disk is full, a folder vanished
        fail(f"{exc.filename or 'output'}: cannot be written ({exc.strerror or exc})",
             EXIT_BAD_INPUT)
    raise exc


@contextmanager
def _watching_interrupts() -> Iterator[_Signalled]:
    """While the command runs, note every SIGINT (then raise KeyboardInterrupt as usual)
    and SIGTERM (then raise ``Terminated``): the command's edge is the one place that may
    hold this process-wide fact. The previous handlers come back when it ends, so a
    command run inside another program (a test's ``CliRunner``) leaves no handler behind:
    one that stayed would make a forked child stuck before its ``exec`` deaf to SIGTERM
    (the likeliest cause of a hung test in CI, stop 36; docs/design.md, "Failures")."""
    seen = _Signalled()
    if threading.current_thread() is not threading.main_thread():
        yield seen
        return

    def on_sigint(signum: int, frame: Any) -> None:
        seen.number = signum
        signal.default_int_handler(signum, frame)

    def on_sigterm(signum: int, frame: Any) -> None:
        # Without this, SIGTERM ended the process at once: a batch's spawned workers
        # went on planning as orphans, and a file being written stayed half-written.
        seen.number = signum
        raise_terminated(signum, frame)

    previous = {number: signal.getsignal(number) for number in (signal.SIGINT, signal.SIGTERM)}
    previous_hook = sys.unraisablehook
    signal.signal(signal.SIGINT, on_sigint)
    signal.signal(signal.SIGTERM, on_sigterm)
    sys.unraisablehook = functools.partial(_signal_again_if_lost, previous_hook)
    try:
        yield seen
    finally:
        sys.unraisablehook = previous_hook
        for number, handler in previous.items():
            signal.signal(number, handler)


SIGNAL_AGAIN_S = 0.05  # after a lost Ctrl-C or SIGTERM: out of the callback that lost it


def _signal_again_if_lost(previous_hook: Callable[[Any], None], unraisable: Any) -> None:
    """A Ctrl-C or SIGTERM whose exception was raised where Python cannot raise it (an
    import lock's weakref callback, a ``__del__``) is only printed, "Exception ignored",
    and the command went on as if never signalled (CI, session 15; a batch worker under
    load, session 20). The same signal is sent to the main thread again a moment later,
    from another thread, so that its handler raises in ordinary code."""
    number = signal_number(unraisable.exc_value)
    if number is None:
        previous_hook(unraisable)
        return
    timer = threading.Timer(SIGNAL_AGAIN_S, _signal_main_thread, (number,))
    timer.daemon = True
    timer.start()


def _signal_main_thread(number: int) -> None:
    with contextlib.suppress(OSError):  # the main thread has already ended
        signal.pthread_kill(threading.main_thread().ident or 0, number)


def output_dir(out: str | None, scenario_name: str,
               files: tuple[str, ...] = PLAN_FILES) -> Path:
    """Where a scenario's files go: ``OUT/NAME`` (default ``outputs/NAME``), created and
    checked writable, ``files`` in it not folders: before any planning, not after it."""
    path = Path(out or "outputs") / scenario_name
    writable_folder(path)
    for name in files:
        if (path / name).is_dir():
            raise OutputError(f"{path / name}: is a folder, so the {name} cannot be written "
                              "there (expected a file or nothing)")
    return path


def writable_folder(path: Path) -> None:
    """Create the folder ``path`` and prove it writable (a probe file) or raise OutputError."""
    try:
        path.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise OutputError(f"{path}: expected an output folder (got a file)") from None
    except OSError as exc:
        raise OutputError(f"{path}: the output folder cannot be created ({exc.strerror})"
                          ) from None
    probe = path / f".vimiqp-probe-{os.getpid()}"
    try:
        probe.touch(exist_ok=False)
        probe.unlink()
    except OSError as exc:
        raise OutputError(f"{path}: the output folder is not writable ({exc.strerror})"
                          ) from None
