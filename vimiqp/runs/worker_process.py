"""The worker processes of a batch pool, and their signals.

A spawned worker ignores Ctrl-C (the parent's to handle, ``sigint_blocked``) and ends on
SIGTERM: at once when idle, by unwinding as ``Terminated`` when busy, so that atomic
writes delete their temporary files. ``stop_workers`` sends it, then SIGKILL after a grace
period to a worker inside a solver call (it sees SIGTERM only when the call returns).
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from typing import Any, NoReturn

from vimiqp.errors import EXIT_TERMINATED, Terminated, raise_terminated

TERMINATE_GRACE_S = 3.0  # a worker inside a solver call sees SIGTERM only when it returns


@contextmanager
def sigint_blocked() -> Iterator[None]:
    """Ignore SIGINT while this thread starts processes, and hold it here meanwhile.

    A spawned process inherits an ignored SIGINT (not the signal mask, which it starts
    with cleared), so a Ctrl-C that reaches it while it still imports (seconds on a slow
    or loaded machine, before ``init_worker`` ignores SIGINT itself) is ignored: without
    this, such a worker printed a KeyboardInterrupt traceback. This thread blocks SIGINT
    first, so a Ctrl-C of that moment stays pending and reaches the restored handler when
    the block ends (unless another thread of this process took it meanwhile)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    handler = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, handler)
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)


def stop_workers(executor: ProcessPoolExecutor) -> None:
    """SIGTERM every worker (a busy one unwinds, so atomic writes delete their temporary
    files), then SIGKILL those still alive after the grace period (inside a solver)."""
    # ProcessPoolExecutor has no public way to stop running calls before Python 3.14.
    procs = list((getattr(executor, "_processes", None) or {}).values())
    for proc in procs:
        proc.terminate()
    deadline = time.monotonic() + TERMINATE_GRACE_S
    for proc in procs:
        proc.join(max(0.0, deadline - time.monotonic()))
        if proc.is_alive():
            proc.kill()
            proc.join(1.0)
    # The workers are gone: waiting lets the executor close its queues (no leaked semaphores).
    executor.shutdown(wait=True, cancel_futures=True)


def init_worker(log_level: int) -> None:
    """Worker set-up: Ctrl-C is the parent's to handle; SIGTERM ends an idle worker."""
    # A worker starts no processes. Under the spawn default, the multiprocessing lock pyomo
    # makes at import is a named semaphore owned by the resource tracker, which warns about
    # a "leak" when a worker stuck in a solver has to be killed; unnamed locks cannot leak.
    multiprocessing.set_start_method("fork", force=True)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # as it started (sigint_blocked)
    signal.signal(signal.SIGTERM, _exit_now)
    sys.unraisablehook = _leave_if_terminated
    logging.basicConfig(level=max(log_level, logging.WARNING),
                        format="%(processName)s %(name)s: %(message)s")
    for noisy in ("pyomo", "matplotlib", "PIL"):
        logging.getLogger(noisy).setLevel(logging.ERROR)


def _leave_if_terminated(unraisable: Any) -> None:
    """A ``Terminated`` raised where Python cannot raise (an import lock's weakref
    callback, a ``__del__``) is only printed, "Exception ignored", and the worker planned
    on until killed (seen under load, session 20). It is ending anyway: it ends here."""
    if isinstance(unraisable.exc_value, Terminated):
        _leave(EXIT_TERMINATED)
    sys.__unraisablehook__(unraisable)


def _exit_now(signum: int, frame: Any) -> None:
    _leave(128 + signum)


def _leave(code: int) -> NoReturn:
    """End the worker now, but run multiprocessing's finalizers first: importing pyomo
    creates a named semaphore, and skipping its cleanup makes the resource tracker warn."""
    from multiprocessing import util

    util._exit_function()  # type: ignore[attr-defined]
    os._exit(code)


def _raise_terminated(signum: int, frame: Any) -> None:
    logging.disable(logging.CRITICAL)  # libraries log their unwinding; the worker is ending
    threading.excepthook = lambda args: None  # and their threads fail (pyomo's tee readers)
    raise_terminated(signum, frame)


def run_in_worker(work: Callable[[Any, Any], Any], job: Any, events: Any) -> Any:
    signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        events.put({"file": job.file, "kind": "started"})
        return work(job, events)
    except Terminated:
        _leave(EXIT_TERMINATED)
    finally:
        signal.signal(signal.SIGTERM, _exit_now)
