"""How many infeasible contact calls the LP relaxation would have rejected (issue #16).

Run: ``.venv/bin/python benchmarks/relaxation_screen.py SCENARIO [TIME_LIMIT] [SEED]``.
Plans the scenario as usual; after each feasibility call it also solves that call's model
with every binary relaxed to [0, 1] and counts the infeasible calls that the relaxation
alone proves infeasible (a relaxation that is infeasible where the call is not would be a
bug: it is counted as "wrong"). Times are wall seconds of this machine.
"""

from __future__ import annotations

import statistics
import sys
import time
from typing import Any

import vimiqp  # noqa: F401  (before numpy: pins its kernels, vimiqp.numerics)

# isort: split
import numpy as np
import pyomo.environ as pyo

import vimiqp.contact.optimise as optimise
from vimiqp.contact import build_model
from vimiqp.contact.edits import pinned
from vimiqp.scenario.reader import load_scenario
from vimiqp.search.forward import plan
from vimiqp.solver import SolverSession

RECORDS: list[dict[str, Any]] = []
_solve_once = optimise._solve_once


def relaxed_status(problem: Any) -> tuple[str, float]:
    """The status of the call's model with its binaries in [0, 1], and the seconds."""
    start = time.perf_counter()
    h = build_model(problem)
    binaries = [v for v in h.model.component_data_objects(pyo.Var)
                if v.is_binary() and not v.fixed]
    lower = [0.0 if v.lb is None else float(v.lb) for v in binaries]
    upper = [1.0 if v.ub is None else float(v.ub) for v in binaries]
    with pinned(binaries, lower, upper, continuous=True):
        outcome = SolverSession(h.model).solve(60.0, rel_gap=1.0)
    return outcome.status, time.perf_counter() - start


def recording(problem: Any, deadline: float, solver: str, grasps: Any = ()) -> Any:
    start = time.perf_counter()
    result = _solve_once(problem, deadline, solver, grasps)
    seconds = time.perf_counter() - start
    if not problem.with_cost:
        relaxed, relaxed_seconds = relaxed_status(problem)
        RECORDS.append({"status": result.status, "seconds": seconds, "relaxed": relaxed,
                        "relaxed_seconds": relaxed_seconds})
    return result


def main(path: str, time_limit: float, seed: int) -> None:
    optimise._solve_once = recording
    scenario = load_scenario(path)
    options = scenario.planner.with_overrides(time_limit=time_limit, seed=seed)
    result = plan(scenario, options, np.random.default_rng(options.seed))
    infeasible = [r for r in RECORDS if r["status"] == "infeasible"]
    caught = [r for r in infeasible if r["relaxed"] == "infeasible"]
    wrong = [r for r in RECORDS if r["status"] != "infeasible" and r["relaxed"] == "infeasible"]
    median = statistics.median(r["relaxed_seconds"] for r in RECORDS) if RECORDS else 0.0
    print(f"{path} seed {seed}: {result.status}; {len(RECORDS)} feasibility calls, "
          f"{len(infeasible)} infeasible ({sum(r['seconds'] for r in infeasible):.1f} s), "
          f"{len(caught)} proved by the LP relaxation; relaxation median {median:.3f} s; "
          f"wrong {len(wrong)}")


if __name__ == "__main__":
    args = sys.argv[1:]
    main(args[0], float(args[1]) if len(args) > 1 else 120.0,
         int(args[2]) if len(args) > 2 else 0)
