"""Contact-trajectory optimisation (Sec. IV-C) build and solve times on the peg object.

Run: ``.venv/bin/python benchmarks/cto_bench.py [--no-cost] [RUNS] [STEPS ...]``
(``--no-cost``: the feasibility calls only). The 0.2 x 0.6 peg of
scenarios/peg.yaml is carried through the air (never touching floor or ceiling), drifting
left by 0.3 m and turning by up to 10 degrees, with 2 fingers; feasibility calls, the
median of RUNS (default 3) per length, time limit 120 s per call; then final-cost calls
at 20 steps: the lift and the pivot of the 0.2 m square of tests/contact/test_contact.py, and
the carry of the peg. Each solve is timed and labelled by phase: a constant grasp (facets pinned,
``vimiqp.contact.schedules``), the one-piece ("coarse") MILP, the exact polish LPs, and
the full ``mccormick_segments`` MILP when the polish fails. "solver s" is wall time of the
solves (the session's model updates included); "load s" is the part of it spent compiling
the model into HiGHS and sending each later edit (``vimiqp.solver.compiled``); "HiGHS s"
is HiGHS's own run time.
"""

from __future__ import annotations

import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import vimiqp  # noqa: F401  (before numpy: pins its kernels, vimiqp.numerics)

# isort: split
import highspy
import numpy as np

import vimiqp.contact.optimise as optimise
from vimiqp.contact import build_problem, solve_cto
from vimiqp.scenario import Scenario
from vimiqp.scenario.reader import load_scenario
from vimiqp.solver import SolveOutcome, SolverSession
from vimiqp.solver.compiled import CompiledHighs

ROOT = Path(__file__).resolve().parents[1]
PEG = ROOT / "scenarios" / "peg.yaml"
sys.path.insert(0, str(ROOT))  # the square scenes the contact tests use, tests/scenes.py
from tests.scenes import lift, pivot, square_scenario  # noqa: E402

TIME_LIMIT = 120.0


class TimedSession(SolverSession):
    """A SolverSession that records (phase, seconds) of every solve."""

    log: list[tuple[str, float]] = []  # noqa: RUF012 - one benchmark process, read after each call

    def solve(self, time_limit: float, rel_gap: float = 1e-4,
              warm_start: bool = False) -> SolveOutcome:
        out = super().solve(time_limit, rel_gap, warm_start)
        TimedSession.log.append((_phase(self.model), out.seconds))
        return out


def _phase(model) -> str:  # noqa: ANN001 - a pyomo model
    free = [v for v in model.component_data_objects()
            if getattr(v, "is_binary", lambda: False)() and v.lb != v.ub]
    if not free:
        return "polish"
    if all(v.lb == v.ub for v in model.T.values()):
        return "grasp"
    pieces = len(model.K)
    return "coarse MILP" if pieces == 1 else f"{pieces}-piece MILP"


HIGHS_RUNS: list[float] = []
LOADS: list[float] = []
_highs_run = highspy.Highs.run
_compile = CompiledHighs.__init__
_sync = CompiledHighs.sync


def _timed_compile(self: CompiledHighs, model: object) -> None:
    start = time.perf_counter()
    try:
        _compile(self, model)  # type: ignore[arg-type]
    finally:
        LOADS.append(time.perf_counter() - start)


def _timed_sync(self: CompiledHighs) -> None:
    start = time.perf_counter()
    try:
        _sync(self)
    finally:
        LOADS.append(time.perf_counter() - start)


def _timed_run(self: highspy.Highs) -> object:
    start = time.perf_counter()
    try:
        return _highs_run(self)
    finally:
        HIGHS_RUNS.append(time.perf_counter() - start)


def cpu_model() -> str:
    """The CPU model name, as the benchmark command reports it."""
    from vimiqp.runs.bench import machine_info

    return str(machine_info()["cpu"])


def carry(steps: int) -> np.ndarray:
    """Poses (steps x 3) of the peg lifted 2 cm, drifting left and turning (radians)."""
    u = np.linspace(0.0, 1.0, steps)
    return np.stack([0.1 - 0.3 * u, 0.32 + 0.01 * np.sin(math.pi * u),
                     math.radians(10.0) * np.sin(math.pi * u / 2)], axis=1)


def one_call(scenario: Scenario, steps: int, with_cost: bool,
             poses: np.ndarray | None = None) -> dict[str, object]:
    poses = carry(steps) if poses is None else poses
    problem = build_problem(scenario, poses, scenario.planner, with_cost=with_cost)
    TimedSession.log = []
    HIGHS_RUNS.clear()
    LOADS.clear()
    t0 = time.perf_counter()
    result = solve_cto(problem, TIME_LIMIT)
    wall = time.perf_counter() - t0
    phases: dict[str, float] = {}
    for kind, sec in TimedSession.log:
        phases[kind] = phases.get(kind, 0.0) + sec
    return {"status": result.status, "wall": wall, "build": result.build_time,
            "solver": sum(phases.values()), "load": sum(LOADS), "highs": sum(HIGHS_RUNS),
            "phases": phases,
            "size": result.size, "polished": result.polished, "gap": result.gap,
            "objective": result.objective, "bound": result.lower_bound,
            "torque": result.torque_residual}


def row(steps: int, calls: list[dict[str, object]]) -> str:
    def med(key: str) -> float:
        return statistics.median(float(c[key]) for c in calls)  # type: ignore[arg-type]

    size = calls[-1]["size"]
    statuses = ",".join(sorted({str(c["status"]) for c in calls}))
    phase_names = sorted({k for c in calls for k in c["phases"]})  # type: ignore[attr-defined]
    phases = " ".join(f"{k} {statistics.median(c['phases'].get(k, 0.0) for c in calls):.3f}"  # type: ignore[attr-defined]
                      for k in phase_names)
    return (f"| {steps} | {size.get('variables')} | {size.get('binaries')} | "  # type: ignore[attr-defined]
            f"{size.get('constraints')} | {statuses} | {med('wall'):.3f} | {med('build'):.3f} | "  # type: ignore[attr-defined]
            f"{med('solver'):.3f} | {med('load'):.3f} | {med('highs'):.3f} | {phases} | "
            f"{sum(bool(c['polished']) for c in calls)}/{len(calls)} |")


def main(runs: int, lengths: list[int], with_cost_calls: bool = True) -> None:
    optimise.SolverSession = TimedSession  # type: ignore[misc]
    highspy.Highs.run = _timed_run  # type: ignore[method-assign]
    CompiledHighs.__init__ = _timed_compile  # type: ignore[method-assign]
    CompiledHighs.sync = _timed_sync  # type: ignore[method-assign]
    scenario = load_scenario(PEG)
    print(f"machine: {os.cpu_count()} cores, {cpu_model()}; Python "
          f"{platform.python_version()}, HiGHS {highspy.Highs().version()}")
    print(f"peg object, 2 fingers, mccormick_segments={scenario.planner.mccormick_segments}, "
          f"median of {runs}, time limit {TIME_LIMIT:.0f} s (size of the last model solved)")
    print("| steps | vars | bins | cons | status | wall s | build s | solver s | load s | "
          "HiGHS s | solver s by phase | polished |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for steps in lengths:
        calls = [one_call(scenario, steps, with_cost=False) for _ in range(runs)]
        print(row(steps, calls), flush=True)
    if not with_cost_calls:
        return
    print("\nfinal-cost calls, 20 steps:\n| trajectory | status | J | bound | gap | wall s | "
          "torque residual N m |\n|---|---|---|---|---|---|---|")
    cases = {"lift of the square": (square_scenario(), lift(20, dy=0.01)),
             "pivot of the square": (square_scenario(), pivot(20)),
             "carry of the peg": (scenario, carry(20))}
    for name, (scene, poses) in cases.items():
        c = one_call(scene, 20, with_cost=True, poses=poses)
        print(f"| {name} | {c['status']} | {c['objective']} | {c['bound']} | {c['gap']} | "
              f"{c['wall']:.1f} | {c['torque']} |", flush=True)


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:] if a != "--no-cost"]
    main(args[0] if args else 3, args[1:] or [10, 20, 40, 80], "--no-cost" not in sys.argv)
