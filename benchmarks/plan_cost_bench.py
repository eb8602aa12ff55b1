"""The final cost over the whole plan (issue #16 item 3): J before and after, the proven
bound and gap, and the time of each whole-plan call, per budget.

Run: ``.venv/bin/python benchmarks/plan_cost_bench.py SCENARIO [ROUNDS ...]``
(ROUNDS default 0: no masters, the exact improvement alone). The scenario is planned
once with ``plan_cost`` off (the search as before issue #16 item 3: the cost J over the
last window only); its plan is then given to ``optimise_plan_cost`` with each number of
masters in turn, from the same stitched contacts, so the rows are before and after on
the same plan in one process. "J stitched" is the whole plan's J as the search left
it.
"""

from __future__ import annotations

import copy
import os
import platform
import sys
import time
from pathlib import Path

from vimiqp.scenario.reader import load_scenario
from vimiqp.search import plan
from vimiqp.search.plan_cost import optimise_plan_cost
from vimiqp.search.trajectory import trajectory_from_plan

TIME_LIMIT = 600.0


def main(argv: list[str]) -> None:
    scenario = load_scenario(Path(argv[0]))
    budgets = [int(a) for a in argv[1:]] or [0]
    options = scenario.planner.with_overrides(plan_cost=False, time_limit=TIME_LIMIT)
    t0 = time.perf_counter()
    searched = plan(scenario, options)
    print(f"# {scenario.name}: {searched.status}, {len(searched.steps)} steps, search "
          f"{time.perf_counter() - t0:.1f} s; {platform.processor() or platform.machine()}, "
          f"load {os.getloadavg()[0]:.1f}")
    final = searched.stats.search.final_cto if searched.stats.search else None
    print(f"# the last window's cost call: {final}")
    print("| masters | J stitched | J after | lower bound | gap | improved | status | s |")
    print("|---|---|---|---|---|---|---|---|")
    for rounds in budgets:
        trajectory = trajectory_from_plan(searched)
        t = time.perf_counter()
        whole = optimise_plan_cost(scenario, copy.deepcopy(trajectory),
                                   options.with_overrides(plan_cost=True, plan_cost_rounds=rounds),
                                   time.perf_counter() + TIME_LIMIT)
        bound = "-" if whole.lower_bound is None else f"{whole.lower_bound:.6g}"
        gap = "-" if whole.gap is None else f"{whole.gap:.3g}"
        print(f"| {rounds} | {whole.start_objective:.6g} | {whole.objective:.6g} | {bound} | "
              f"{gap} | {whole.improved} | {whole.result.status} | "
              f"{time.perf_counter() - t:.1f} |", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
