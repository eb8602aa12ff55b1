"""The exception tree of vimiqp.

Only the CLI catches these: it prints one line and sets the exit status.
Infeasible problems and time limits are *results*, never exceptions.
"""

from __future__ import annotations

import signal
from types import FrameType

EXIT_INTERRUPTED = 130  # as a shell reports a process that SIGINT ended
EXIT_TERMINATED = 128 + signal.SIGTERM  # 143, as a shell reports a process SIGTERM ended


class Terminated(BaseException):
    """SIGTERM reached a command (``kill``, ``timeout``, a scheduler) or a busy batch
    worker (its pool stopping): unwinds the stack as Ctrl-C does, so no partial file is
    left. Not an error and not an ``Exception``, so that nothing on the way catches it."""


def raise_terminated(signum: int, frame: FrameType | None) -> None:
    """A SIGTERM handler: unwind as ``Terminated`` (the core of every SIGTERM handler)."""
    raise Terminated


# The one table of how a signal ends a command: the exception it unwinds as, and the
# line and status the user sees (the console script before its imports, the CLI's
# commands, and a lost signal sent again all read it).
SIGNAL_OF: dict[type[BaseException], int] = {KeyboardInterrupt: signal.SIGINT,
                                             Terminated: signal.SIGTERM}
SIGNAL_EXITS: dict[int, tuple[str, int]] = {signal.SIGINT: ("interrupted", EXIT_INTERRUPTED),
                                            signal.SIGTERM: ("terminated", EXIT_TERMINATED)}


def signal_number(exc: BaseException | None) -> int | None:
    """The signal ``exc`` unwinds from (a KeyboardInterrupt or ``Terminated``, or a
    subclass of either), or None for any other exception."""
    return next((n for kind, n in SIGNAL_OF.items() if isinstance(exc, kind)), None)


def signal_exit(exc: BaseException) -> tuple[str, int]:
    """The line and exit status of the signal ``exc`` unwinds from (``signal_number``)."""
    number = signal_number(exc)
    if number is None:
        raise ValueError(f"not a signal's exception: {exc!r}")
    return SIGNAL_EXITS[number]


class VimiqpError(Exception):
    """Base class of every error vimiqp raises on purpose."""


class ScenarioError(VimiqpError):
    """A scenario file breaks the `vimiqp.scenario/1` format.

    The message reads ``FILE: KEY: what is wrong (got VALUE)``.
    """

    def __init__(self, file: str, key: str, problem: str, line: int | None = None) -> None:
        self.file = file
        self.key = key
        self.problem = problem
        self.line = line
        where = f"{file}:{line}" if line is not None else file
        super().__init__(f"{where}: {key}: {problem}")


class OptionsError(VimiqpError, ValueError):
    """A planner option is out of its range (``planner.NAME: expected ... (got ...)``).

    Also a ``ValueError``, since a bad value is what it is."""


class PlanFileError(VimiqpError):
    """A plan file is malformed (not `vimiqp.plan/1`)."""


class MotionFileError(VimiqpError):
    """A motion file for ``vimiqp contacts`` is malformed (``FILE:LINE: what is wrong``)."""


class OutputError(VimiqpError):
    """An output folder or file cannot be written (``FOLDER: what is wrong``)."""


class GeometryError(VimiqpError):
    """Geometry that cannot be processed (degenerate polygons, empty free space)."""


class SolverError(VimiqpError):
    """The solver is missing or crashed (not: infeasible or out of time)."""


class SimulationError(VimiqpError):
    """A plan cannot be simulated: MuJoCo cannot build its model, or the simulation's
    options do not fit the plan (e.g. a timestep that does not divide its dt)."""
