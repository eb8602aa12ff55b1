"""The ``stats`` object of a plan file: how the plan was found, as typed records.

Times are seconds of wall clock inside the planner. The JSON keys are a contract
(docs/plan-format.md): keys may be added, never renamed or dropped. Reading is lenient:
a stats object from another tool or an older version always reads, and whatever does not
fit a typed record (unknown keys, a partial or differently typed group) is kept verbatim
in ``PlanStats.extra`` and written back unchanged.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, TypeVar

__all__ = ["CheckStats", "FinalCto", "PlanStats", "RoadmapStats", "ScreenStats", "SearchStats",
           "SimulationStats", "VerificationStats", "stats_from_dict", "stats_to_dict"]

Json = dict[str, Any]
T = TypeVar("T")


@dataclass(frozen=True)
class RoadmapStats:
    """The roadmap level: its regions and edges, value-iteration sweeps, the seed of the
    search and the time to build and value the roadmap (s)."""

    nodes: int = 0
    edges: int = 0
    value_iterations: int = 0
    seed: int = 0
    time_s: float = 0.0

    def to_dict(self) -> Json:
        return {"roadmap_nodes": self.nodes, "roadmap_edges": self.edges,
                "value_iterations": self.value_iterations, "seed": self.seed,
                "roadmap_time_s": self.time_s}

    @classmethod
    def from_dict(cls, d: Json) -> RoadmapStats:
        return cls(nodes=_int(d["roadmap_nodes"]), edges=_int(d["roadmap_edges"]),
                   value_iterations=_int(d["value_iterations"]), seed=_int(d["seed"]),
                   time_s=_float(d["roadmap_time_s"]))


@dataclass(frozen=True)
class FinalCto:
    """The last contact optimisation, the one with the quadratic cost J: its objective
    (upper bound), the proven lower bound, their relative gap, the exact torque residual
    (N m) and whether the solution was polished. None: the solver did not report it.

    Added keys (issue #16): ``steps``, how many steps the cost covers (the whole plan's
    when ``whole_plan``, else the last window's; None in older files);
    ``start_objective``, the whole plan's J as the search stitched it from its windows,
    before the whole-plan call; ``improved``, whether that call's contacts replaced the
    stitched ones (else the objective is the stitched plan's J). Added later, and written
    only when there is one: ``bound_block_steps``, the steps per block of the block bound
    (``planner.plan_cost_bound_steps``; the lower bound is then the best of it and the
    masters')."""

    objective: float | None = None
    lower_bound: float | None = None
    gap: float | None = None
    torque_residual: float | None = None
    polished: bool = False
    steps: int | None = None
    whole_plan: bool = False
    start_objective: float | None = None
    improved: bool = False
    bound_block_steps: int | None = None

    def to_dict(self) -> Json:
        out: Json = {"objective": self.objective, "lower_bound": self.lower_bound,
                     "gap": self.gap, "torque_residual": self.torque_residual,
                     "polished": self.polished, "steps": self.steps,
                     "whole_plan": self.whole_plan, "start_objective": self.start_objective,
                     "improved": self.improved}
        if self.bound_block_steps is not None:  # only with a block bound: older files as read
            out["bound_block_steps"] = self.bound_block_steps
        return out

    @classmethod
    def from_dict(cls, d: Json) -> FinalCto:
        return cls(objective=_maybe_float(d["objective"]),
                   lower_bound=_maybe_float(d["lower_bound"]), gap=_maybe_float(d["gap"]),
                   torque_residual=_maybe_float(d["torque_residual"]),
                   polished=_bool(d["polished"]), steps=_maybe_int(d["steps"]),
                   whole_plan=_bool(d["whole_plan"]),
                   start_objective=_maybe_float(d["start_objective"]),
                   improved=_bool(d["improved"]),
                   bound_block_steps=_maybe_int(d.get("bound_block_steps")))


@dataclass(frozen=True)
class SearchStats:
    """The forward search: regions expanded, contact optimisations (calls, build and solve
    time, s), sampling time (s), edges and motions tried, rejections by reason, whether
    contacts were solved incrementally, edges given up after ``edge_rejections`` rejected
    motions, edges reopened for their next motions after the region they reached was
    backtracked out of (``edge_resamples``), arrivals whose contacts were solved again with
    another grasp (``arrival_regrasps``; a refused one is an ``arrival regrasp ...``
    entry of ``rejections``), the final cost solve (None: none ran), and the
    contact windows kept: how many, how many of them polished to exact torques, and the
    worst exact torque residual among them (of m g R, R the largest com-to-vertex
    distance; None: none kept). Every step of the plan comes from a kept window, so that
    worst residual bounds the plan's."""

    nodes_explored: int = 0
    cto_calls: int = 0
    cto_time_s: float = 0.0
    cto_build_time_s: float = 0.0
    cto_solve_time_s: float = 0.0
    motion_time_s: float = 0.0
    edges_tried: int = 0
    samples_tried: int = 0
    edges_given_up: int = 0
    edges_resampled: int = 0
    arrivals_regrasped: int = 0
    rejections: Mapping[str, int] = field(default_factory=dict)
    incremental: bool = True
    final_cto: FinalCto | None = None
    windows_kept: int = 0
    windows_polished: int = 0
    worst_torque_residual: float | None = None

    def to_dict(self) -> Json:
        return {"nodes_explored": self.nodes_explored, "cto_calls": self.cto_calls,
                "cto_time_s": self.cto_time_s, "cto_build_time_s": self.cto_build_time_s,
                "cto_solve_time_s": self.cto_solve_time_s, "motion_time_s": self.motion_time_s,
                "edges_tried": self.edges_tried, "samples_tried": self.samples_tried,
                "edges_given_up": self.edges_given_up,
                "edges_resampled": self.edges_resampled,
                "arrivals_regrasped": self.arrivals_regrasped, "rejections": dict(self.rejections),
                "incremental": self.incremental,
                "final_cto": None if self.final_cto is None else self.final_cto.to_dict(),
                "windows_kept": self.windows_kept, "windows_polished": self.windows_polished,
                "worst_torque_residual": self.worst_torque_residual}

    @classmethod
    def from_dict(cls, d: Json) -> SearchStats:
        final = d["final_cto"]
        return cls(
            nodes_explored=_int(d["nodes_explored"]), cto_calls=_int(d["cto_calls"]),
            cto_time_s=_float(d["cto_time_s"]), cto_build_time_s=_float(d["cto_build_time_s"]),
            cto_solve_time_s=_float(d["cto_solve_time_s"]),
            motion_time_s=_float(d["motion_time_s"]), edges_tried=_int(d["edges_tried"]),
            samples_tried=_int(d["samples_tried"]),
            edges_given_up=_int(d.get("edges_given_up", 0)),  # added in session 16
            edges_resampled=_int(d.get("edges_resampled", 0)),  # added in session 17
            arrivals_regrasped=_int(d.get("arrivals_regrasped", 0)),  # added in session 25
            rejections=_counts(d["rejections"]),
            incremental=_bool(d["incremental"]),
            final_cto=None if final is None else FinalCto.from_dict(final),
            windows_kept=_int(d["windows_kept"]), windows_polished=_int(d["windows_polished"]),
            worst_torque_residual=_maybe_float(d["worst_torque_residual"]))


@dataclass(frozen=True)
class ScreenStats:
    """The quasi-static screen of sampled motions (issue #17; docs/design.md): knot LPs
    solved, motions discarded before a contact call, slower retries proposed (time
    scaling) and how many of them passed, and the time spent screening (s)."""

    knots_screened: int = 0
    motions_screened_out: int = 0
    motions_retimed: int = 0
    retimed_motions_passed: int = 0
    screen_time_s: float = 0.0

    def to_dict(self) -> Json:
        return {"knots_screened": self.knots_screened,
                "motions_screened_out": self.motions_screened_out,
                "motions_retimed": self.motions_retimed,
                "retimed_motions_passed": self.retimed_motions_passed,
                "screen_time_s": self.screen_time_s}

    @classmethod
    def from_dict(cls, d: Json) -> ScreenStats:
        return cls(knots_screened=_int(d["knots_screened"]),
                   motions_screened_out=_int(d["motions_screened_out"]),
                   motions_retimed=_int(d["motions_retimed"]),
                   retimed_motions_passed=_int(d["retimed_motions_passed"]),
                   screen_time_s=_float(d["screen_time_s"]))


@dataclass(frozen=True)
class CheckStats:
    """One check of the independent verification: its worst value (SI units; None when
    there was nothing finite to measure), the threshold, plan-format rule and where."""

    name: str
    rule: int
    value: float | None
    threshold: float
    passed: bool
    where: str

    def to_dict(self) -> Json:
        return {"name": self.name, "rule": self.rule, "value": self.value,
                "threshold": self.threshold, "passed": self.passed, "where": self.where}

    @classmethod
    def from_dict(cls, d: Json) -> CheckStats:
        return cls(name=_str(d["name"]), rule=_int(d["rule"]), value=_maybe_float(d["value"]),
                   threshold=_float(d["threshold"]), passed=_bool(d["passed"]),
                   where=_str(d["where"]))


@dataclass(frozen=True)
class VerificationStats:
    """The verification recorded with a plan: passed iff every check passed."""

    passed: bool
    checks: tuple[CheckStats, ...] = ()

    def to_dict(self) -> Json:
        return {"passed": self.passed, "checks": [c.to_dict() for c in self.checks]}

    @classmethod
    def from_dict(cls, d: Json) -> VerificationStats:
        checks = d["checks"]
        if not isinstance(checks, list):
            raise TypeError("checks: not a list")
        return cls(passed=_bool(d["passed"]),
                   checks=tuple(CheckStats.from_dict(c) for c in checks))


@dataclass(frozen=True)
class SimulationStats:
    """The plan executed in MuJoCo (``--simulate``, docs/simulation.md): passed when the
    object ends within the tolerances; final error of the centre of mass (m) and of the
    angle (degrees; None: the simulation did not finish), the largest tracking error (m:
    an object vertex's distance from its planned place) and its step, the first step
    beyond the tracking threshold, the first step dropped or out of the world (None:
    never), wall time (s) and a one-line diagnosis."""

    passed: bool
    final_position_error_m: float | None = None
    final_angle_error_deg: float | None = None
    worst_tracking_error_m: float | None = None
    worst_tracking_step: int = 0
    first_divergence_step: int | None = None
    dropped_step: int | None = None
    left_world_step: int | None = None
    wall_time_s: float = 0.0
    diagnosis: str = ""

    def to_dict(self) -> Json:
        return {"passed": self.passed, "final_position_error_m": self.final_position_error_m,
                "final_angle_error_deg": self.final_angle_error_deg,
                "worst_tracking_error_m": self.worst_tracking_error_m,
                "worst_tracking_step": self.worst_tracking_step,
                "first_divergence_step": self.first_divergence_step,
                "dropped_step": self.dropped_step, "left_world_step": self.left_world_step,
                "wall_time_s": self.wall_time_s, "diagnosis": self.diagnosis}

    @classmethod
    def from_dict(cls, d: Json) -> SimulationStats:
        return cls(passed=_bool(d["passed"]),
                   final_position_error_m=_maybe_float(d["final_position_error_m"]),
                   final_angle_error_deg=_maybe_float(d["final_angle_error_deg"]),
                   worst_tracking_error_m=_maybe_float(d["worst_tracking_error_m"]),
                   worst_tracking_step=_int(d["worst_tracking_step"]),
                   first_divergence_step=_maybe_int(d["first_divergence_step"]),
                   dropped_step=_maybe_int(d["dropped_step"]),
                   left_world_step=_maybe_int(d["left_world_step"]),
                   wall_time_s=_float(d["wall_time_s"]), diagnosis=_str(d["diagnosis"]))


@dataclass(frozen=True)
class PlanStats:
    """How a plan was found. A group is None when its level did not run (no roadmap for
    ``vimiqp contacts``, no search when the roadmap found no path, no verification before
    the pipeline's). ``planning_time_s`` is the whole planning time (s); ``extra`` holds the
    stats keys of a read file that no typed field takes, written back as they were."""

    planning_time_s: float | None = None
    roadmap: RoadmapStats | None = None
    search: SearchStats | None = None
    verification: VerificationStats | None = None
    extra: Mapping[str, Any] = field(default_factory=dict)
    simulation: SimulationStats | None = None  # --simulate only
    screen: ScreenStats | None = None  # the search's quasi-static screen (issue #17)


_ROADMAP_KEYS = tuple(RoadmapStats().to_dict())
_SEARCH_KEYS = tuple(SearchStats().to_dict())


def stats_to_dict(stats: PlanStats) -> Json:
    """The JSON ``stats`` object: roadmap keys, ``planning_time_s``, search keys,
    ``screen`` (when the search sampled motions), ``verification``, ``simulation`` (when
    simulated), then the extra keys (in the order the planner has always written)."""
    out: Json = {}
    if stats.roadmap is not None:
        out |= stats.roadmap.to_dict()
    if stats.planning_time_s is not None:
        out["planning_time_s"] = stats.planning_time_s
    if stats.search is not None:
        out |= stats.search.to_dict()
    if stats.screen is not None:
        out["screen"] = stats.screen.to_dict()
    if stats.verification is not None:
        out["verification"] = stats.verification.to_dict()
    if stats.simulation is not None:
        out["simulation"] = stats.simulation.to_dict()
    return out | {k: v for k, v in stats.extra.items() if k not in out}


def stats_from_dict(raw: Mapping[str, Any]) -> PlanStats:
    """The typed stats of a parsed ``stats`` object; never raises (see the module doc)."""
    rest = dict(raw)
    roadmap = _take(rest, _ROADMAP_KEYS, RoadmapStats.from_dict, RoadmapStats.to_dict)
    planning = _take(rest, ("planning_time_s",), _planning_time, _planning_time_dict)
    search = _take(rest, _SEARCH_KEYS, SearchStats.from_dict, SearchStats.to_dict)
    verification = _take(rest, ("verification",), _verification, _verification_dict)
    simulation = _take(rest, ("simulation",), _simulation, _simulation_dict)
    screen = _take(rest, ("screen",), _screen, _screen_dict)
    return PlanStats(planning_time_s=planning, roadmap=roadmap, search=search,
                     verification=verification, extra=rest, simulation=simulation,
                     screen=screen)


def _take(rest: Json, keys: tuple[str, ...], build: Callable[[Json], T],
          dump: Callable[[T], Json]) -> T | None:
    """The typed record of ``keys`` popped from ``rest``; None (and ``rest`` untouched)
    unless every key is there and the record writes back exactly what was read."""
    if not all(k in rest for k in keys):
        return None
    part = {k: rest[k] for k in keys}
    try:
        record = build(part)
    except (TypeError, ValueError, KeyError):
        return None
    if dump(record) != part:
        return None
    for k in keys:
        del rest[k]
    return record


def _planning_time(d: Json) -> float:
    return _float(d["planning_time_s"])


def _planning_time_dict(seconds: float) -> Json:
    return {"planning_time_s": seconds}


def _verification(d: Json) -> VerificationStats:
    return VerificationStats.from_dict(_mapping(d["verification"]))


def _verification_dict(verification: VerificationStats) -> Json:
    return {"verification": verification.to_dict()}


def _simulation(d: Json) -> SimulationStats:
    return SimulationStats.from_dict(_mapping(d["simulation"]))


def _simulation_dict(simulation: SimulationStats) -> Json:
    return {"simulation": simulation.to_dict()}


def _screen(d: Json) -> ScreenStats:
    return ScreenStats.from_dict(_mapping(d["screen"]))


def _screen_dict(screen: ScreenStats) -> Json:
    return {"screen": screen.to_dict()}


def _mapping(value: Any) -> Json:
    if not isinstance(value, dict):
        raise TypeError(f"not a mapping: {value!r}")
    return value


def _int(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise TypeError(f"not an integer: {value!r}")
    return value


def _float(value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TypeError(f"not a number: {value!r}")
    return float(value)


def _maybe_float(value: Any) -> float | None:
    return None if value is None else _float(value)


def _maybe_int(value: Any) -> int | None:
    return None if value is None else _int(value)


def _bool(value: Any) -> bool:
    if not isinstance(value, bool):
        raise TypeError(f"not a boolean: {value!r}")
    return value


def _str(value: Any) -> str:
    if not isinstance(value, str):
        raise TypeError(f"not a string: {value!r}")
    return value


def _counts(value: Any) -> dict[str, int]:
    return {_str(k): _int(v) for k, v in _mapping(value).items()}
