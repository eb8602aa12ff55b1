"""The whole plan's proven lower bound on J from blocks of steps (issue #16 item 3): per
block size, the bound, the gap to the plan's J, the seconds, and each block's bound next
to the plan's own J over that block's steps (what the gap is made of).

Run: ``.venv/bin/python benchmarks/plan_bound_bench.py SCENARIO [BLOCK_STEPS[xPIECES] ...]``
(default 10; ``5x12``: blocks of 5 steps on a 12-piece torque envelope instead of the
planner's one-piece ``coarse_segments``, to show what the envelope costs the bound). The
scenario is planned once with its own options (the whole-plan cost on,
no bound); its plan's J is then bounded with each block size in turn, in one process.
"""

from __future__ import annotations

import os
import platform
import sys
import time
from dataclasses import replace
from pathlib import Path

from vimiqp.contact import block_lower_bound, build_problem
from vimiqp.contact.cost import solution_cost
from vimiqp.contact.decode import ContactSolution
from vimiqp.scenario.reader import load_scenario
from vimiqp.search import plan
from vimiqp.search.plan_cost import _stitched_solution, _whole_plan_problem
from vimiqp.search.trajectory import trajectory_from_plan

TIME_LIMIT = 1800.0


def main(argv: list[str]) -> None:
    scenario = load_scenario(Path(argv[0]))
    sizes = argv[1:] or ["10"]
    options = scenario.planner.with_overrides(time_limit=TIME_LIMIT)
    t0 = time.perf_counter()
    searched = plan(scenario, options)
    final = searched.stats.search.final_cto if searched.stats.search else None
    assert final is not None and final.objective is not None, searched.message
    print(f"# {scenario.name}: {searched.status}, {len(searched.steps)} steps, J "
          f"{final.objective:.6g}, search {time.perf_counter() - t0:.1f} s; "
          f"{platform.processor() or platform.machine()}, load {os.getloadavg()[0]:.1f}")
    trajectory = trajectory_from_plan(searched)
    whole = _whole_plan_problem(scenario, trajectory, options)
    stitched = _stitched_solution(trajectory, whole)
    for setting in sizes:
        size, _, pieces = setting.partition("x")
        envelope = whole if not pieces else replace(
            whole, options=whole.options.with_overrides(coarse_segments=int(pieces)))
        t = time.perf_counter()
        bound = block_lower_bound(scenario, envelope, int(size),
                                  time.perf_counter() + TIME_LIMIT)
        seconds = time.perf_counter() - t
        assert bound.bound is not None, bound.status
        gap = (final.objective - bound.bound) / abs(final.objective)
        print(f"## blocks of {size}, {pieces or whole.options.coarse_segments}-piece "
              f"envelope: bound {bound.bound:.6g}, gap {gap:.3f}, {seconds:.1f} s, "
              f"load {os.getloadavg()[0]:.1f}")
        print("| steps | block bound | the plan's J over them |")
        print("|---|---|---|")
        for block in bound.blocks:
            own = build_problem(scenario, whole.poses[:block.end], options,
                                first_step=block.first, with_cost=True)
            steps = slice(block.first, block.end)
            part = ContactSolution(block.first, stitched.positions[:, steps],
                                   stitched.forces[:, steps], stitched.facets[:, steps],
                                   stitched.s[:, steps], stitched.env_forces,
                                   stitched.ground_forces)
            shown = "-" if block.bound is None else f"{block.bound:.6g}"
            print(f"| {block.first}-{block.end - 1} | {shown} | "
                  f"{solution_cost(own, part):.6g} |", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
