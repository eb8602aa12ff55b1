"""How the command's deadline reaches a HiGHS run: an LP's or QP's time_limit option, a
MIP's user interrupt (and a time_limit option just after the deadline, the backstop), and
the signals held while a MIP runs.

The command's deadline reaches a MIP through HiGHS's MIP interrupt callback, which HiGHS
calls between nodes and root rounds. That callback is Python code run from HiGHS's C++ code.
A signal handler's exception raised there (Ctrl-C's KeyboardInterrupt, a batch worker's
SIGTERM) would be lost inside HiGHS: seen as "Solve error", and a plan that ignored
Ctrl-C. So while the run lasts, SIGINT and SIGTERM are only recorded; the callback then
interrupts the run, and the signal's own handler runs when the run returns, as it did
when HiGHS ran without callbacks.
"""

from __future__ import annotations

import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import highspy

from vimiqp.solver.compiled import CompiledHighs

HELD_SIGNALS = (signal.SIGINT, signal.SIGTERM)
MIP_INTERRUPT = highspy.cb.HighsCallbackType.kCallbackMipInterrupt


# seconds after the deadline at which a MIP's own time_limit stops it, if the interrupt
# callback has not: HiGHS does not call it inside an LP, and a node LP of insert-slot-01's
# search ran on for about 700 s past a 60-s deadline (docs/design.md, "The solver adapter")
MIP_BACKSTOP = 1.0


def time_limit_option(compiled: CompiledHighs, seconds: float) -> float:
    """The time_limit option for HiGHS's next run of ``compiled``, ``seconds`` from now.

    HiGHS 1.16 compares an LP's or QP's limit with a run clock that adds up over every
    run of one Highs object (after a long master the next LP stopped at once), so the
    clock so far is added: the limit falls ``seconds`` from now. A MIP is timed by its
    own run, but HiGHS's source gives each sub-MIP the MIP's limit less its timer's
    reading; if that is the added-up clock, a sub-MIP given the seconds left alone could
    find its limit spent at once, the likely cause of session 10's master that took
    another path under a 60-s limit it never reached (docs/performance.md, "The block
    bound and the time limit"). With the clock added, no part of a MIP should reach its
    limit before ``seconds`` plus ``MIP_BACKSTOP`` from now. Its deadline is its user interrupt
    (``deadline_interrupt``); the limit is the backstop for a node LP that never returns
    to the callback. A call that ends after the deadline counts as ``time_limit``
    whatever it found (``contact.optimise._clocked``), so the limit chooses nothing a
    plan keeps."""
    limit = seconds + float(compiled.highs.getRunTime())
    return limit + MIP_BACKSTOP if compiled.has_integers else limit


@contextmanager
def deadline_interrupt(compiled: CompiledHighs, deadline: float) -> Iterator[None]:
    """Interrupt a MIP run of ``compiled`` at ``deadline`` (a ``time.perf_counter()``
    reading) or at a held signal: HiGHS then ends it as "Interrupted by user" (status
    ``time_limit``; the caller's deadline check ends the call, the signal's handler the
    command). An LP or QP run is left to its time_limit option."""
    if not compiled.has_integers:
        yield
        return
    with held_signals() as held:

        def check(kind: Any, message: str, data_out: Any, data_in: Any, user: Any) -> None:
            # HiGHS keeps the flag from one run to the next: it is set every time
            data_in.user_interrupt = bool(held) or time.perf_counter() >= deadline

        highs = compiled.highs
        highs.setCallback(check, None)
        highs.startCallback(MIP_INTERRUPT)
        try:
            yield
        finally:
            highs.stopCallback(MIP_INTERRUPT)


@contextmanager
def held_signals() -> Iterator[list[int]]:
    """Record SIGINT and SIGTERM instead of handling them, and yield the list they are
    recorded in; on leaving, restore the handlers and run the first held signal's own
    handler (its exception, e.g. KeyboardInterrupt, is raised here). Outside the main
    thread nothing is held: Python runs signal handlers only in the main thread, so no
    handler can run inside a callback there."""
    held: list[int] = []
    if threading.current_thread() is not threading.main_thread():
        yield held
        return
    previous: dict[int, Any] = {number: signal.getsignal(number) for number in HELD_SIGNALS}
    for signum in HELD_SIGNALS:
        signal.signal(signum, lambda number, frame: held.append(number))
    try:
        yield held
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        if held:
            _deliver(held[0], previous[held[0]])


def _deliver(number: int, handler: Any) -> None:
    """Run ``handler`` (as ``signal.getsignal`` gave it) for signal ``number``."""
    if callable(handler):
        handler(number, None)
    elif handler == signal.SIG_DFL:
        signal.raise_signal(number)  # the default action, now that it is restored
