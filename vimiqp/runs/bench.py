"""The benchmark of the paper's experiments (Sec. VI): the per-scenario timing table against
the reported times, the complexity analysis of Fig. 9 on the corridor, and ablations.

Every run goes through ``vimiqp.runs.batch.run_batch`` and its ``plan_job`` (spawned
worker processes, one plan per job, a crashing run costs only its own row) and is recorded
with its status, whatever it is: timeouts and failures are data here, never hidden. Times
are the planner's own ``PlanStats`` (seconds, wall clock inside the worker). Nothing here
prints. The goals, distances and fits of the complexity analysis live in
``vimiqp.runs.complexity``, re-exported here.
"""

from __future__ import annotations

import dataclasses
import importlib.metadata
import logging
import os
import platform
import statistics
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

from vimiqp.errors import VimiqpError
from vimiqp.options import PlannerOptions
from vimiqp.planfile import PlanStats, RoadmapStats, SearchStats, read_plan
from vimiqp.runs.batch import BatchJob, BatchRow, OnEvent, run_batch
from vimiqp.runs.complexity import (
    COUNTERS,
    LINEAR_R2,
    LineFit,
    Pose3,
    complexity_summary,
    fit_line,
    goals_along,
    goals_with_arc,
    roadmap_path_poses,
    se2_distance,
)
from vimiqp.scenario.reader import load_scenario

__all__ = [
    "COUNTERS", "FORMAT", "LINEAR_R2", "PAPER_TIMES_S", "BenchJob", "BenchResult",
    "BenchSettings", "LineFit", "Pose3", "RunRecord", "ScenarioSummary", "ablation_summary",
    "complexity_jobs", "complexity_summary", "fit_line", "goals_along",
    "goals_with_arc", "machine_info", "main_jobs", "random_order_option", "record_from_row",
    "roadmap_path_poses", "run_bench", "run_jobs", "se2_distance", "summarise",
]

log = logging.getLogger(__name__)

FORMAT = "vimiqp.bench/1"
# Reported planning times of the paper (Sec. VI-A, VI-B), seconds, Gurobi on the authors' machine.
PAPER_TIMES_S = {"block-pivot": 0.2, "corridor": 7.2, "peg-in-wall": 2.5, "t-unpeg": 6.3,
                 "unpeg": 3.2, "unpeg-traversal": 9.6}


@dataclass(frozen=True)
class BenchSettings:
    """What to run: scenario files, runs per scenario (seeds 0..repeat-1), seconds per
    plan, worker processes, intermediate goals of the complexity analysis."""

    files: tuple[str, ...]
    out: str = "outputs"
    repeat: int = 3
    time_limit: float = 40.0
    jobs: int = 2
    complexity: bool = True
    ablations: bool = True
    goals: int = 8
    complexity_scenario: str = "corridor"


@dataclass(frozen=True)
class BenchJob(BatchJob):
    """A batch job with a variant label; its plan goes into ``out`` itself (no NAME/)."""

    variant: str = "default"
    out_is_folder: bool = True


@dataclass(frozen=True)
class RunRecord:
    """One plan: its status (a plan status, ``error`` or ``bad_input``) and statistics.
    Times in seconds; ``distance`` (m) is the goal's SE(2) distance from the start,
    ``path_distance`` (m) how far along the source path the goal lies."""

    scenario: str
    variant: str
    seed: int
    status: str
    verified: bool
    planning_time_s: float | None
    cto_build_time_s: float = 0.0
    cto_solve_time_s: float = 0.0
    motion_time_s: float = 0.0
    roadmap_time_s: float = 0.0
    steps: int = 0
    cto_calls: int = 0
    nodes_explored: int = 0
    value_iterations: int = 0
    goal: Pose3 | None = None
    distance: float | None = None
    path_distance: float | None = None  # m, SE(2) arc length along the path the goal was taken from
    message: str = ""
    plan: str | None = None

    @property
    def success(self) -> bool:
        """Solved and passed the independent verification."""
        return self.status == "solved" and self.verified


@dataclass(frozen=True)
class ScenarioSummary:
    """The table row of one scenario over its runs (times in seconds, shares of the
    planning time spent building and solving contact optimisations)."""

    scenario: str
    runs: int
    successes: int
    statuses: tuple[tuple[str, int], ...]
    time_median_s: float | None
    time_min_s: float | None
    time_max_s: float | None
    success_median_s: float | None
    build_share: float | None
    solve_share: float | None
    steps_median: float | None
    cto_calls_median: float | None
    paper_s: float | None
    ratio: float | None  # success_median_s / paper_s


@dataclass(frozen=True)
class BenchResult:
    """Everything one benchmark run measured."""

    machine: dict[str, Any]
    settings: BenchSettings
    records: tuple[RunRecord, ...]
    summaries: tuple[ScenarioSummary, ...]
    ablations: dict[str, Any] = field(default_factory=dict)
    complexity: dict[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        return {"format": FORMAT, "machine": self.machine,
                "settings": dataclasses.asdict(self.settings),
                "summaries": [dataclasses.asdict(s) for s in self.summaries],
                "ablations": self.ablations, "complexity": self.complexity,
                "runs": [dataclasses.asdict(r) for r in self.records]}


def machine_info() -> dict[str, Any]:
    """Cores, CPU model (/proc/cpuinfo), OS, Python and solver-stack versions."""
    def version(package: str) -> str:
        try:
            return importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            return "not installed"
    return {"cores": os.cpu_count(), "cpu": _cpu_model(), "os": platform.platform(),
            "python": platform.python_version(), "highs": version("highspy"),
            "pyomo": version("pyomo"), "numpy": version("numpy"),
            "shapely": version("shapely")}


def _cpu_model(path: str = "/proc/cpuinfo") -> str:
    try:
        with open(path, encoding="utf-8") as handle:
            for line in handle:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def record_from_row(row: BatchRow, job: BenchJob, distance: float | None = None,
                    path_distance: float | None = None) -> RunRecord:
    """A run's record: the batch row plus the counters of its plan file's stats."""
    stats = _plan_stats(row.plan)
    search = stats.search or SearchStats()
    roadmap = stats.roadmap or RoadmapStats()
    return RunRecord(
        scenario=row.scenario, variant=job.variant, seed=int(job.seed or 0), status=row.status,
        verified=bool(row.verified), planning_time_s=row.time_s,
        cto_build_time_s=search.cto_build_time_s, cto_solve_time_s=search.cto_solve_time_s,
        motion_time_s=search.motion_time_s, roadmap_time_s=roadmap.time_s, steps=row.steps,
        cto_calls=row.cto_calls, nodes_explored=search.nodes_explored,
        value_iterations=roadmap.value_iterations, goal=job.goal,
        distance=distance, path_distance=path_distance, message=row.message, plan=row.plan)


def _plan_stats(plan: str | None) -> PlanStats:
    """The stats of a run's plan file (empty without a readable one)."""
    if plan is not None:
        try:
            return read_plan(plan).stats
        except (OSError, VimiqpError) as exc:
            log.warning("cannot read %s: %s", plan, exc)
    return PlanStats()


def run_jobs(jobs: Sequence[BenchJob], workers: int, on_event: OnEvent | None = None,
             distances: Sequence[float | None] | None = None,
             path_distances: Sequence[float | None] | None = None) -> list[RunRecord]:
    """Run the jobs in ``workers`` processes; one record per job, in order."""
    if not jobs:
        return []
    rows = run_batch(jobs, workers, on_event)
    dist = list(distances) if distances is not None else [None] * len(jobs)
    along = list(path_distances) if path_distances is not None else [None] * len(jobs)
    return [record_from_row(r, j, d, a)
            for r, j, d, a in zip(rows, jobs, dist, along, strict=True)]


def _median(values: Sequence[float]) -> float | None:
    return float(statistics.median(values)) if values else None


def summarise(scenario: str, records: Sequence[RunRecord]) -> ScenarioSummary:
    """The table row of one scenario: median and range over every run that reports a time
    (timeouts at their limit), the median of the successful runs against the paper."""
    times = [r.planning_time_s for r in records if r.planning_time_s is not None]
    good = [r.planning_time_s for r in records if r.success and r.planning_time_s is not None]
    timed = [r for r in records if r.planning_time_s]
    statuses: dict[str, int] = {}
    for r in records:
        statuses[r.status] = statuses.get(r.status, 0) + 1
    paper = PAPER_TIMES_S.get(scenario)
    solved_median = _median(good)
    return ScenarioSummary(
        scenario=scenario, runs=len(records), successes=sum(r.success for r in records),
        statuses=tuple(sorted(statuses.items())), time_median_s=_median(times),
        time_min_s=min(times) if times else None, time_max_s=max(times) if times else None,
        success_median_s=solved_median,
        build_share=_median([r.cto_build_time_s / (r.planning_time_s or 1) for r in timed]),
        solve_share=_median([r.cto_solve_time_s / (r.planning_time_s or 1) for r in timed]),
        steps_median=_median([r.steps for r in records if r.success]),
        cto_calls_median=_median([r.cto_calls for r in records]),
        paper_s=paper,
        ratio=None if paper is None or solved_median is None else solved_median / paper)


def random_order_option() -> str | None:
    """The planner option that orders successors randomly, if the planner has one."""
    names = {f.name for f in fields(PlannerOptions)}
    return "successor_order" if "successor_order" in names else None


def ablation_summary(records: Sequence[RunRecord], seed: int = 0) -> dict[str, Any]:
    """Each variant against the default on the same scenario and seed: status, time and
    the time ratio variant/default (when both succeed)."""
    by_key = {(r.scenario, r.variant, r.seed): r for r in records}
    variants = sorted({r.variant for r in records} - {"default", "complexity"})
    rows = []
    for variant in variants:
        for r in (r for r in records if r.variant == variant):
            base = by_key.get((r.scenario, "default", r.seed))
            if base is None:
                continue
            both = r.success and base.success and base.planning_time_s and r.planning_time_s
            rows.append({"variant": variant, "scenario": r.scenario, "seed": r.seed,
                         "default_status": base.status, "default_success": base.success,
                         "default_time_s": base.planning_time_s, "variant_status": r.status,
                         "variant_success": r.success, "variant_time_s": r.planning_time_s,
                         "time_ratio": (r.planning_time_s or 0) / (base.planning_time_s or 1)
                         if both else None})
    return {"seed": seed, "rows": rows, "variants": variants}


def complexity_jobs(settings: BenchSettings, file: str, records: Sequence[RunRecord]
                    ) -> tuple[list[BenchJob], list[float], list[float], str]:
    """The intermediate-goal jobs of Fig. 9 on ``file``, their distances from the start,
    their arc lengths along the source path (m) and where the goals came from (a solved
    plan of the benchmark, else the roadmap)."""
    scenario = load_scenario(file)
    solved = sorted((r for r in records if r.scenario == scenario.name
                     and r.variant == "default" and r.success and r.plan), key=lambda r: r.seed)
    if solved:
        path: Sequence[Sequence[float]] = [s.pose for s in read_plan(solved[0].plan or "").steps]
        source = f"poses of the solved plan with seed {solved[0].seed}"
    else:
        path = roadmap_path_poses(scenario)
        source = "region centres of the roadmap's best region path (no run solved)"
    picked = goals_with_arc(scenario, path, settings.goals) if len(path) > 1 else ()
    goals, along = [g for g, _ in picked], [a for _, a in picked]
    rho, start = scenario.object.radius_of_gyration, scenario.start.as_tuple()
    jobs = [BenchJob(file=file, out=_run_dir(settings, "complexity", f"goal{k:02d}"), seed=0,
                     time_limit=settings.time_limit, render=False, variant="complexity",
                     goal=g) for k, g in enumerate(goals)]
    return jobs, [se2_distance(start, g, rho) for g in goals], along, source


def _run_dir(settings: BenchSettings, variant: str, name: str) -> str:
    return str(Path(settings.out) / "bench" / "runs" / variant / name)


def main_jobs(settings: BenchSettings) -> list[BenchJob]:
    """Every scenario with seeds 0..repeat-1, then the ablation variants with seed 0."""
    jobs = [BenchJob(file=f, out=_run_dir(settings, "default", f"{Path(f).stem}-s{seed}"),
                     seed=seed, time_limit=settings.time_limit, render=False)
            for f in settings.files for seed in range(settings.repeat)]
    if settings.ablations:
        variants: list[tuple[str, bool | None, tuple[tuple[str, Any], ...]]] = [
            ("whole-trajectory", False, ())]
        option = random_order_option()
        if option is not None:
            variants.append(("random-order", None, ((option, "random"),)))
        jobs += [BenchJob(file=f, out=_run_dir(settings, name, f"{Path(f).stem}-s0"), seed=0,
                          time_limit=settings.time_limit, render=False, incremental=inc,
                          variant=name, overrides=extra)
                 for name, inc, extra in variants for f in settings.files]
    return jobs


def run_bench(settings: BenchSettings, on_event: OnEvent | None = None) -> BenchResult:
    """Run the whole benchmark (timing table, ablations, complexity analysis)."""
    jobs = main_jobs(settings)
    records = run_jobs(jobs, settings.jobs, on_event)
    names = list(dict.fromkeys(r.scenario for r in records if r.variant == "default"))
    summaries = tuple(summarise(n, [r for r in records if r.scenario == n
                                    and r.variant == "default"]) for n in names)
    ablations = ablation_summary(records) if settings.ablations else {}
    if settings.ablations and random_order_option() is None:
        ablations["random_order"] = (
            "missing: the planner has no option to try successors in random order; it needs "
            "PlannerOptions.successor_order: 'value' | 'random' (default 'value')")
    complexity: dict[str, Any] = {}
    if settings.complexity:
        complexity, done = _complexity(settings, records, on_event)
        records = records + done
    return BenchResult(machine_info(), settings, tuple(records), summaries, ablations,
                       complexity)


def _complexity(settings: BenchSettings, records: Sequence[RunRecord],
                on_event: OnEvent | None) -> tuple[dict[str, Any], list[RunRecord]]:
    file = next((f for f in settings.files if Path(f).stem == settings.complexity_scenario),
                None)
    if file is None:
        return {"skipped": f"{settings.complexity_scenario} is not among the scenarios"}, []
    jobs, distances, along, source = complexity_jobs(settings, file, records)
    done = run_jobs(jobs, settings.jobs, on_event, distances, along)
    return complexity_summary(done, source) | {"scenario": settings.complexity_scenario}, done
