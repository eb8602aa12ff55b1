"""The Dask engine of ``vimiqp batch --scheduler``: the same jobs as Dask tasks.

``run_dask`` submits every job to a dask.distributed cluster, a ``LocalCluster`` of worker
processes made here (``local``) or one already running (``tcp://HOST:PORT``), and collects
the rows in the jobs' order. The task is the batch's own work function (``ship_job``): it
plans in a temporary folder on the worker and returns the row and the files' bytes, which
this process writes (``Shipment.deliver``) as each task ends. Workers therefore need
vimiqp and its pinned packages, but no shared file system; ``check_workers`` refuses
workers whose versions differ from this process's (they could make other plans).

A task whose worker dies is retried by the scheduler; once it has been on
``ALLOWED_FAILURES + 1`` dying workers (the LocalCluster's setting; an existing cluster
keeps its own) it is an ``error`` row and the other tasks go on. A KeyboardInterrupt
cancels every task, closes the client (and the LocalCluster with its workers) and
propagates; tasks already running on an existing cluster finish there unseen.

dask is an optional dependency (``pip install 'vimiqp[dask]'``): it is imported only when
an engine is made, and nothing else in vimiqp imports this module. Nothing here prints.
"""

from __future__ import annotations

import importlib.metadata
import logging
import multiprocessing
import shutil
import signal
import tempfile
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from vimiqp.errors import VimiqpError
from vimiqp.runs.batch import WORKER_DIED, BatchJob, BatchRow, OnEvent, Work, one_line
from vimiqp.runs.transfer import ship_job

__all__ = ["ALLOWED_FAILURES", "EngineError", "check_workers", "dask_setup", "package_versions",
           "run_dask"]

log = logging.getLogger(__name__)

ALLOWED_FAILURES = 1  # a task may be on one dying worker and is retried; the second is final
POLL_S = 0.25  # seconds between looks at the finished and the running tasks
CONNECT_TIMEOUT_S = 30.0
VERSIONED = ("vimiqp", "pyomo", "highspy", "numpy", "scipy", "shapely")  # decide the plans


class EngineError(VimiqpError):
    """The Dask engine cannot run: dask missing, no cluster there, workers that differ."""


def run_dask(jobs: Sequence[BatchJob], scheduler: str, workers: int,
             on_event: OnEvent | None = None, work: Work = ship_job) -> list[BatchRow]:
    """Run every job as a Dask task on ``scheduler`` (``local``: a LocalCluster of
    ``workers`` single-threaded processes; else the address of a running scheduler); one
    row per job, in the jobs' order. ``on_event`` gets ``{"job", "file", "kind":
    "started" | "done", ...}`` here ("done" carries the row)."""
    distributed = _distributed()
    rows: dict[int, BatchRow] = {}
    with _quiet_logs(), _client(distributed, scheduler, workers) as client:
        check_workers(client)
        futures = [client.submit(work, job, None, pure=False) for job in jobs]
        index = {future.key: i for i, future in enumerate(futures)}
        try:
            _collect(client, distributed, futures, index, jobs, rows, on_event)
        except BaseException:
            client.cancel(futures, force=True)
            raise
    return [rows[i] for i in range(len(jobs))]


def _collect(client: Any, distributed: Any, futures: list[Any], index: dict[Any, int],
             jobs: Sequence[BatchJob], rows: dict[int, BatchRow],
             on_event: OnEvent | None) -> None:
    finished = distributed.as_completed(futures)
    started: set[int] = set()
    while len(rows) < len(jobs):
        done = finished.next_batch(block=False)
        if not done:
            if on_event is not None:
                _report_started(client, index, jobs, started, on_event)
            time.sleep(POLL_S)
            continue
        for future in done:
            i = index[future.key]
            rows[i] = _row(future, jobs[i], distributed)
            if on_event is not None:
                on_event({"job": i, "file": jobs[i].file, "kind": "done", "row": rows[i]})


def _row(future: Any, job: BatchJob, distributed: Any) -> BatchRow:
    """The row of a finished task, its files written here."""
    try:
        result = future.result()
    except distributed.KilledWorker:
        return job.error_row(f"{WORKER_DIED}, on every worker Dask tried")
    except Exception as exc:  # the task raised, or its result was lost
        return job.error_row(f"{type(exc).__name__}: {one_line(exc)}")
    return result if isinstance(result, BatchRow) else result.deliver()


def _report_started(client: Any, index: dict[Any, int], jobs: Sequence[BatchJob],
                    started: set[int], on_event: OnEvent) -> None:
    """"started" events for the tasks the scheduler has given to a worker."""
    try:
        processing = client.processing()
    except Exception:  # the board's nicety only: never the batch's end
        return
    for keys in processing.values():
        for key in keys:
            i = index.get(key)
            if i is not None and i not in started:
                started.add(i)
                on_event({"job": i, "file": jobs[i].file, "kind": "started"})


def check_workers(client: Any) -> None:
    """Refuse workers whose vimiqp or solver stack differs from this process's."""
    here = package_versions()
    try:
        there = client.run(package_versions)
    except Exception as exc:
        raise EngineError(f"--scheduler: the workers cannot run vimiqp ({one_line(exc)}); "
                          "install vimiqp on every worker") from None
    for worker, versions in sorted(there.items()):
        differ = [f"{name} {versions.get(name)} (here {here[name]})" for name in VERSIONED
                  if versions.get(name) != here[name]]
        if differ:
            raise EngineError(f"--scheduler: worker {worker} has other versions: "
                              f"{', '.join(differ)}; install the same (make install)")


def package_versions() -> dict[str, str | None]:
    """The versions of the packages that decide the plans (None: not installed)."""
    versions: dict[str, str | None] = {}
    for name in VERSIONED:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def dask_setup(worker: Any) -> None:
    """Preload of the LocalCluster's workers: Ctrl-C in the terminal is the batch's to
    handle (it closes the cluster), not each worker's; and, as in the pool's workers
    (``vimiqp.runs.batch``), the lock pyomo makes at import is an unnamed one, which a
    worker killed inside a solver cannot leak. The worker's own dask logs are silenced:
    a task's failure reaches the batch as its row, and a Ctrl-C that closes the cluster
    would otherwise print each worker's failed heartbeat with a traceback (seen under
    load, tests/runs/test_sweep_engines.py)."""
    multiprocessing.set_start_method("fork", force=True)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    for noisy in ("pyomo", "matplotlib", "PIL"):
        logging.getLogger(noisy).setLevel(logging.ERROR)
    logging.getLogger("distributed").setLevel(logging.CRITICAL)


def _distributed() -> Any:
    try:
        import distributed
    except ImportError:
        raise EngineError("--scheduler needs dask.distributed: pip install 'vimiqp[dask]'"
                          ) from None
    return distributed


@contextmanager
def _client(distributed: Any, scheduler: str, workers: int) -> Iterator[Any]:
    if scheduler != "local":
        try:
            client = distributed.Client(scheduler, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError, ValueError) as exc:
            raise EngineError(f"--scheduler {scheduler}: cannot connect to a Dask scheduler "
                              f"there ({one_line(exc)})") from None
        with client:
            yield client
        return
    import dask

    # Each worker runs one task at a time (no task waits on a worker that may die), and a
    # task that was on two dying workers is final. Everything listens on loopback only; the
    # scheduler's HTTP server (it always has one) on a free port, not on 8787.
    # The workers' temporary folders (their runs' and Dask's own) go into one folder that
    # is removed with the cluster: a worker stopped inside a plan leaves nothing behind.
    scratch = tempfile.mkdtemp(prefix="vimiqp-dask-")
    try:
        with dask.config.set({"distributed.scheduler.worker-saturation": 1.0,
                              "temporary-directory": scratch}):
            cluster = distributed.LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR,
                preload=[__name__], env={"TMPDIR": scratch}, local_directory=scratch,
                scheduler_kwargs={"allowed_failures": ALLOWED_FAILURES, "dashboard": False})
        with cluster, distributed.Client(cluster) as client:
            yield client
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


@contextmanager
def _quiet_logs() -> Iterator[None]:
    """The scheduler and nannies of a LocalCluster log every start and stop at INFO in this
    process: only their errors reach the batch's log."""
    logger = logging.getLogger("distributed")
    level = logger.level
    logger.setLevel(logging.ERROR)
    try:
        yield
    finally:
        logger.setLevel(level)
