"""``vimiqp bench --suite generated``: plan and verify every task of the generated suite
(``scenarios/generated/``, issue #17) and sum the results up by task class.

The runs go through ``vimiqp.runs.bench.run_jobs`` (``run_batch``'s worker processes, one
plan per job, the plan verified by the independent verifier); a failure is a row like any
other, with the cause its plan gives: status, the message naming the level that failed,
and the contact level's rejections by reason. Times are the planner's own (s). Nothing
here prints.
"""

from __future__ import annotations

import dataclasses
import statistics
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from vimiqp.planfile import SearchStats, read_plan
from vimiqp.runs.batch import OnEvent
from vimiqp.runs.bench import BenchJob, RunRecord, machine_info, run_jobs
from vimiqp.runs.report import machine_line
from vimiqp.suite.classes import CLASSES

__all__ = ["FORMAT", "SUITE_FOLDER", "ClassSummary", "SuiteFailure", "SuiteResult",
           "SuiteSettings", "class_of", "run_suite", "suite_jobs", "suite_markdown"]

FORMAT = "vimiqp.bench-suite/1"
SUITE_FOLDER = {"generated": "scenarios/generated"}  # --suite NAME -> its scenario folder


@dataclass(frozen=True)
class SuiteSettings:
    """The suite's files, the seeds each is planned with, seconds per plan, workers and
    the output folder (runs in OUT/suite-NAME/runs/, the report beside them)."""

    files: tuple[str, ...]
    suite: str = "generated"
    out: str = "outputs"
    seeds: tuple[int, ...] = (0,)
    time_limit: float = 60.0
    jobs: int = 1

    @property
    def folder(self) -> Path:
        return Path(self.out) / f"suite-{self.suite}"


@dataclass(frozen=True)
class SuiteFailure:
    """A run that is not solved and verified: its status, the plan's message (which level
    failed, and why), the sampled motions' rejections by reason (most frequent first), and
    how far the search got: contact calls, regions expanded, contact windows kept."""

    scenario: str
    seed: int
    status: str
    verified: bool
    message: str
    rejections: tuple[tuple[str, int], ...]
    cto_calls: int = 0
    nodes_explored: int = 0
    windows_kept: int = 0


@dataclass(frozen=True)
class ClassSummary:
    """The table row of one task class over its runs: counts, the median time (s) of the
    runs that succeeded, the median contact calls of all runs and of the successful ones,
    the statuses and every failure."""

    task_class: str
    runs: int
    successes: int
    solved_median_s: float | None
    cto_calls_median: float | None
    solved_cto_calls_median: float | None
    statuses: tuple[tuple[str, int], ...]
    failures: tuple[SuiteFailure, ...]

    @property
    def success_rate(self) -> float:
        return self.successes / self.runs if self.runs else 0.0


@dataclass(frozen=True)
class SuiteResult:
    """Everything one suite run measured."""

    machine: dict[str, Any]
    settings: SuiteSettings
    records: tuple[RunRecord, ...]
    classes: tuple[ClassSummary, ...]

    @property
    def successes(self) -> int:
        return sum(r.success for r in self.records)

    def as_dict(self) -> dict[str, Any]:
        return {"format": FORMAT, "machine": self.machine,
                "settings": dataclasses.asdict(self.settings),
                "successes": self.successes, "runs": len(self.records),
                "classes": [dataclasses.asdict(c) | {"success_rate": c.success_rate}
                            for c in self.classes],
                "records": [dataclasses.asdict(r) for r in self.records]}


def class_of(scenario: str) -> str:
    """The task class a generated scenario's name starts with ("other" for none)."""
    return next((c for c in CLASSES if scenario.startswith(c + "-")), "other")


def suite_jobs(settings: SuiteSettings) -> list[BenchJob]:
    """One job per file and seed, its plan into OUT/suite-NAME/runs/STEM-sSEED/."""
    return [BenchJob(file=f, out=str(settings.folder / "runs" / f"{Path(f).stem}-s{seed}"),
                     seed=seed, time_limit=settings.time_limit, render=False,
                     variant=settings.suite)
            for f in settings.files for seed in settings.seeds]


def _median(values: Sequence[float]) -> float | None:
    return float(statistics.median(values)) if values else None


def _failure(record: RunRecord) -> SuiteFailure:
    search = SearchStats()
    if record.plan is not None and Path(record.plan).is_file():
        search = read_plan(record.plan).stats.search or search
    ranked = tuple(sorted(search.rejections.items(), key=lambda kv: (-kv[1], kv[0])))
    return SuiteFailure(record.scenario, record.seed, record.status, record.verified,
                        record.message, ranked, record.cto_calls, record.nodes_explored,
                        search.windows_kept)


def summarise_class(task_class: str, records: Sequence[RunRecord]) -> ClassSummary:
    """The row of one class (``records`` are its runs)."""
    good = [r for r in records if r.success]
    statuses: dict[str, int] = {}
    for r in records:
        key = r.status if r.success or r.status != "solved" else "solved, not verified"
        statuses[key] = statuses.get(key, 0) + 1
    return ClassSummary(
        task_class=task_class, runs=len(records), successes=len(good),
        solved_median_s=_median([r.planning_time_s for r in good
                                 if r.planning_time_s is not None]),
        cto_calls_median=_median([r.cto_calls for r in records]),
        solved_cto_calls_median=_median([r.cto_calls for r in good]),
        statuses=tuple(sorted(statuses.items())),
        failures=tuple(_failure(r) for r in records if not r.success))


def run_suite(settings: SuiteSettings, on_event: OnEvent | None = None) -> SuiteResult:
    """Plan and verify every task of the suite; one row per class, in ``CLASSES`` order."""
    records = run_jobs(suite_jobs(settings), settings.jobs, on_event)
    names = [c for c in (*CLASSES, "other") if any(class_of(r.scenario) == c for r in records)]
    classes = tuple(summarise_class(c, [r for r in records if class_of(r.scenario) == c])
                    for c in names)
    return SuiteResult(machine_info(), settings, tuple(records), classes)


def _num(value: float | None, fmt: str = ".1f") -> str:
    return "n/a" if value is None else format(value, fmt)


def suite_markdown(result: SuiteResult) -> str:
    """results.md: machine, settings, the table by class and every failure's cause."""
    s, runs = result.settings, len(result.records)
    lines = [f"# vimiqp bench --suite {s.suite}", "",
             f"Machine: {machine_line(result.machine)}.", "",
             f"Settings: {len(s.files)} tasks, seeds {', '.join(map(str, s.seeds))}, time "
             f"limit {s.time_limit:g} s per plan, {s.jobs} worker processes. Success = "
             "solved and verified. Times are medians of the successful runs; contact calls "
             "the median of all runs (of the successful ones in brackets).", "",
             f"Total: {result.successes} of {runs} "
             f"({100 * result.successes / runs if runs else 0:.0f} %).", "",
             "| class | runs | solved & verified | success | median time s | contact calls "
             "| statuses |", "|---|---|---|---|---|---|---|"]
    for c in result.classes:
        statuses = ", ".join(f"{k} {v}" for k, v in c.statuses)
        lines.append(f"| {c.task_class} | {c.runs} | {c.successes} | "
                     f"{100 * c.success_rate:.0f} % | {_num(c.solved_median_s)} | "
                     f"{_num(c.cto_calls_median, 'g')} ({_num(c.solved_cto_calls_median, 'g')})"
                     f" | {statuses} |")
    lines += ["", "## Failures by class", ""]
    for c in result.classes:
        for f in c.failures:
            top = ", ".join(f"{k} {v}" for k, v in f.rejections[:3]) or "none"
            status = f.status if f.status != "solved" else "solved, NOT verified"
            lines.append(f"- {c.task_class}: {f.scenario} (seed {f.seed}): {status}: "
                         f"{f.message or '(no message)'} Rejections: {top}; "
                         f"{f.cto_calls} contact calls, {f.nodes_explored} regions expanded, "
                         f"{f.windows_kept} contact windows kept.")
    if not any(c.failures for c in result.classes):
        lines.append("None.")
    return "\n".join(lines) + "\n"
