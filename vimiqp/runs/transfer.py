"""Runs whose files travel back to the batch: workers need no shared file system.

``ship_job`` is the work function of ``vimiqp batch`` on every engine (worker processes,
Dask): it plans a job with ``plan_job`` into a private temporary folder where it runs,
records the run's identity in the plan (``stats.run_key``, docs/plan-format.md) and returns
a ``Shipment``: the row and the bytes of every file the pipeline wrote. ``deliver`` writes
them into the run's folder in the batch's own process, each atomically and ``plan.json``
last (a stale ``plan.json`` is removed first), so a folder never holds a plan.json whose
pictures are missing or belong to another run. ``finished_row`` is ``--resume``'s test:
the folder already holds a finished plan of the same run.

Nothing here prints.
"""

from __future__ import annotations

import dataclasses
import tempfile
from dataclasses import dataclass
from pathlib import Path, PurePosixPath
from typing import Any

from vimiqp.errors import PlanFileError
from vimiqp.fileio import atomic_path
from vimiqp.planfile import FinalCto, Plan, SearchStats, read_plan, write_plan
from vimiqp.runs.batch import BatchJob, BatchRow, plan_job

__all__ = ["PICTURES", "PLAN", "RUN_KEY", "Shipment", "finished_row", "row_from_plan",
           "ship_job"]

PLAN = "plan.json"
PICTURES = ("plan.png", "plan.gif")  # what the pipeline draws when asked to render
RUN_KEY = "run_key"  # the stats key of a run's identity (vimiqp.runs.sweep.run_key)


@dataclass(frozen=True)
class Shipment:
    """A finished job on its way back: its row, the folder (as the batch names it) and
    the files (path relative to the folder, bytes). No files for an ``error`` row."""

    row: BatchRow
    folder: str
    files: tuple[tuple[str, bytes], ...] = ()

    def deliver(self) -> BatchRow:
        """Write the files into the folder (atomically, ``plan.json`` last); the row."""
        folder = Path(self.folder)
        if self.files:
            (folder / PLAN).unlink(missing_ok=True)
        for name, data in sorted(self.files, key=lambda item: item[0] == PLAN):
            relative = PurePosixPath(name)
            if relative.is_absolute() or ".." in relative.parts:
                raise ValueError(f"a shipped file must stay in its folder (got {name!r})")
            with atomic_path(folder.joinpath(*relative.parts)) as tmp:
                tmp.write_bytes(data)
        return self.row


def ship_job(job: BatchJob, events: Any = None) -> Shipment:
    """Plan ``job`` in a temporary folder here and return its row and files (the batch's
    work function: in a worker process or a Dask worker). Never raises for a scenario's
    own failure (``plan_job``)."""
    with tempfile.TemporaryDirectory(prefix="vimiqp-run-") as tmp:
        row = plan_job(dataclasses.replace(job, out=tmp, out_is_folder=True), events)
        folder = job.folder(row.scenario)
        if row.plan is None or row.status in ("error", "bad_input"):
            return Shipment(row, str(folder))
        files = _read_files(Path(tmp), job.run_key)
    return Shipment(dataclasses.replace(row, plan=str(folder / PLAN)), str(folder), files)


def _read_files(folder: Path, run_key: str) -> tuple[tuple[str, bytes], ...]:
    """Every file under ``folder`` (relative POSIX path, bytes); the plan with its key."""
    if run_key:
        plan = read_plan(folder / PLAN)
        extra = dict(plan.stats.extra) | {RUN_KEY: run_key}
        write_plan(dataclasses.replace(plan, stats=dataclasses.replace(plan.stats,
                                                                       extra=extra)),
                   folder / PLAN)
    return tuple((path.relative_to(folder).as_posix(), path.read_bytes())
                 for path in sorted(folder.rglob("*")) if path.is_file())


def finished_row(job: BatchJob) -> BatchRow | None:
    """The row of ``job`` read from its folder when that holds a finished plan of this very
    run (the same ``run_key``) and, if the job renders, its pictures; else None."""
    folder = job.folder(job.name)
    if not job.run_key or not (folder / PLAN).is_file():
        return None
    try:
        plan = read_plan(folder / PLAN)
    except (PlanFileError, OSError, UnicodeDecodeError):
        return None  # not a plan of ours (read_plan names what is wrong; resume re-plans)
    if plan.stats.extra.get(RUN_KEY) != job.run_key:
        return None
    if job.render and not all((folder / name).is_file() for name in PICTURES):
        return None
    return dataclasses.replace(row_from_plan(job.file, plan, folder / PLAN),
                               values=job.values, resumed=True)


def row_from_plan(file: str, plan: Plan, path: Path) -> BatchRow:
    """The summary row of a plan file (``row_from_outcome`` for a plan read back)."""
    search = plan.stats.search or SearchStats()
    final = search.final_cto or FinalCto()
    verification = plan.stats.verification
    return BatchRow(scenario=plan.scenario, file=file, status=plan.status,
                    time_s=plan.stats.planning_time_s, steps=len(plan.steps),
                    cto_calls=search.cto_calls, gap=final.gap, objective=final.objective,
                    verified=None if verification is None else verification.passed,
                    message=plan.message, plan=str(path))
