"""The summary of a batch or sweep: one row per run with the values it was run with, and
per-group success rates and median times for every swept key.

A group is the runs that share one value of one swept key (``scenario`` when several
files are planned, each ``--set`` key with more than one value, ``seed``): its runs (every
status but ``bad_input``, which never ran), how many are a success (solved and verified),
the success rate and the median planning time of the successful runs (s; None without
one). Files: ``summary.json`` (settings, counts, rows, swept keys, groups), ``summary.csv``
(the rows, one column per swept or set key after ``scenario``) and ``groups.csv``.

Nothing here prints.
"""

from __future__ import annotations

import csv
import io
import json
import statistics
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from vimiqp.fileio import write_json_atomic, write_text_atomic
from vimiqp.runs.batch import (
    CSV_COLUMNS,
    ROW_STATUSES,
    SIMULATION_COLUMNS,
    SUMMARY_FORMAT,
    BatchRow,
)

__all__ = ["GROUP_COLUMNS", "Group", "group_rows", "success", "value_keys",
           "write_sweep_summary"]

GROUP_COLUMNS = ("key", "value", "runs", "solved", "success_rate", "median_time_s")


@dataclass(frozen=True)
class Group:
    """The runs with ``key`` = ``value``: how many, how many solved and verified, and the
    median planning time (s) of those (None when none is)."""

    key: str
    value: Any
    runs: int
    solved: int
    median_time_s: float | None

    @property
    def success_rate(self) -> float:
        return self.solved / self.runs if self.runs else 0.0

    def as_dict(self) -> dict[str, Any]:
        return {"key": self.key, "value": self.value, "runs": self.runs,
                "solved": self.solved, "success_rate": self.success_rate,
                "median_time_s": self.median_time_s}


def success(row: BatchRow) -> bool:
    """A run is a success when its plan is solved and passed the verification."""
    return row.status == "solved" and bool(row.verified)


def group_rows(rows: Sequence[BatchRow], keys: Sequence[str]) -> tuple[Group, ...]:
    """The groups of every key in ``keys``, each key's values in the order they first
    appear (the sweep's order)."""
    groups: list[Group] = []
    ran = [row for row in rows if row.status != "bad_input"]
    for key in keys:
        members: dict[str, tuple[Any, list[BatchRow]]] = {}
        for row in ran:
            values = dict(row.values)
            if key != "scenario" and key not in values:
                continue
            value = row.scenario if key == "scenario" else values[key]
            members.setdefault(json.dumps(value, sort_keys=True), (value, []))[1].append(row)
        for value, group in members.values():
            times = [r.time_s for r in group if success(r) and r.time_s is not None]
            groups.append(Group(key, value, len(group), sum(success(r) for r in group),
                                statistics.median(times) if times else None))
    return tuple(groups)


def value_keys(rows: Sequence[BatchRow]) -> tuple[str, ...]:
    """Every key some row was run with, in the order they first appear."""
    keys: dict[str, None] = {}
    for row in rows:
        keys.update(dict.fromkeys(key for key, _ in row.values))
    return tuple(keys)


def write_sweep_summary(rows: Sequence[BatchRow], folder: Path, settings: dict[str, Any],
                        swept: Sequence[str]) -> tuple[Path, Path, Path]:
    """Write ``summary.json``, ``summary.csv`` and ``groups.csv`` into ``folder`` (each
    atomically); return their paths."""
    groups = group_rows(rows, swept)
    data = summary_dict(rows, settings) | {"swept": list(swept),
                                           "groups": [g.as_dict() for g in groups]}
    json_path = write_json_atomic(data, folder / "summary.json")
    keys = value_keys(rows)
    simulated = SIMULATION_COLUMNS if any(r.sim_passed is not None for r in rows) else ()
    columns = (CSV_COLUMNS[0], *keys, *CSV_COLUMNS[1:], *simulated)
    table = []
    for row in rows:
        fields = row.as_dict()
        table.append({**{k: _cell(v) for k, v in fields.items() if k in columns},
                      **{k: _cell(v) for k, v in row.values}})
    csv_path = write_text_atomic(_csv(columns, table), folder / "summary.csv")
    group_table = [g.as_dict() | {"value": _cell(g.value)} for g in groups]
    groups_path = write_text_atomic(_csv(GROUP_COLUMNS, group_table), folder / "groups.csv")
    return json_path, csv_path, groups_path


def _csv(columns: Sequence[str], table: list[dict[str, Any]]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(columns), lineterminator="\n")
    writer.writeheader()
    for line in table:
        writer.writerow({k: "" if v is None else v for k, v in line.items()})
    return buffer.getvalue()


def _cell(value: Any) -> Any:
    """A value in a CSV cell: scalars as they are, lists and mappings as JSON."""
    return json.dumps(value, separators=(",", ":")) if isinstance(value, list | dict) else value


def summary_dict(rows: Sequence[BatchRow], settings: dict[str, Any]) -> dict[str, Any]:
    """The JSON of ``summary.json``: the batch's settings, status counts and rows."""
    counts = {s: sum(r.status == s for r in rows) for s in ROW_STATUSES}
    return {"format": SUMMARY_FORMAT, "settings": settings,
            "counts": {k: v for k, v in counts.items() if v},
            "rows": [r.as_dict() for r in rows]}


def write_summary(rows: Sequence[BatchRow], folder: Path,
                  settings: dict[str, Any]) -> tuple[Path, Path]:
    """Write ``folder/summary.json`` and ``folder/summary.csv``, each atomically."""
    json_path = write_json_atomic(summary_dict(rows, settings), folder / "summary.json")
    buffer = io.StringIO()
    simulated = any(r.sim_passed is not None for r in rows)
    columns = CSV_COLUMNS + (SIMULATION_COLUMNS if simulated else ())
    writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n", restval="",
                            extrasaction="ignore")  # a sweep's values: runs.summary
    writer.writeheader()
    for row in rows:
        writer.writerow({k: "" if v is None else v for k, v in row.as_dict().items()})
    return json_path, write_text_atomic(buffer.getvalue(), folder / "summary.csv")
