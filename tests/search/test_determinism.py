"""Same scenario, options and seed: the same plan, on a fast or a slow machine.

The planner's clock is made to run eleven times fast (a machine eleven times slower, as
every duration the planner measures is eleven times longer, inside solves too: HiGHS's
interrupt callback reads the same clock) and the plans are compared step by step,
exactly: no choice of the search or of a contact call may depend on the clock (issue
#14). One sagittal and one traversal scenario. The time limit is generous, as the clock
may only end a command. Before the work budgets (commit ca6f7e1), the corridor's plan
changed at step 64 under a slowed solver; with a fourfold slowdown it did not, hence
eleven. Since issue #13's stricter physics the corridor makes 65 contact calls, so the
sagittal case is now the unpeg (13 calls).

Until session 14 every solve slept ten times its own duration instead: the same slower
machine, as the planner sees it, but 5-6 minutes of sleep on a slow machine.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from tests.paths import SCENARIOS
from vimiqp.planfile import Plan
from vimiqp.scenario.reader import load_scenario
from vimiqp.search import plan

pytestmark = pytest.mark.slow
CLOCK_SPEEDUP = 11.0  # seconds the planner's clock counts per real second
TIME_LIMIT = 1e5  # seconds of that clock: never reached, so only the clock's speed differs


def _plan(name: str) -> Plan:
    scenario = load_scenario(SCENARIOS / name)
    options = scenario.planner.with_overrides(time_limit=TIME_LIMIT)
    return plan(scenario, options, np.random.default_rng(options.seed))


def _fast_clock(monkeypatch: pytest.MonkeyPatch) -> None:
    """Make ``time.perf_counter``, the planner's one clock, run CLOCK_SPEEDUP times fast."""
    real = time.perf_counter
    origin = real()
    monkeypatch.setattr(time, "perf_counter",
                        lambda: origin + CLOCK_SPEEDUP * (real() - origin))


@pytest.mark.parametrize("name", ["unpeg.yaml", "unpeg-traversal.yaml"])
def test_a_slower_machine_gives_the_same_plan(monkeypatch: pytest.MonkeyPatch,
                                              name: str) -> None:
    fast = _plan(name)
    _fast_clock(monkeypatch)
    slow = _plan(name)
    assert fast.status == slow.status == "solved"
    # the clock really ran fast: the same work measured as (at least) five times longer
    assert slow.stats.planning_time_s > 5 * fast.stats.planning_time_s
    assert slow.steps == fast.steps
    assert slow.node_path == fast.node_path
    assert slow.stats.search is not None and fast.stats.search is not None
    assert slow.stats.search.cto_calls == fast.stats.search.cto_calls
    assert slow.stats.search.final_cto == fast.stats.search.final_cto
