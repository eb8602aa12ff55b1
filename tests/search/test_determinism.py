"""Same scenario, options and seed: the same plan, on a fast or a slow machine.

The solver is slowed artificially (every solve sleeps ten times its own duration, a
machine eleven times slower) and the plans are compared step by step, exactly: no choice of
the search or of a contact call may depend on the clock (issue #14). One sagittal and one
traversal scenario. The time limit is generous, as the clock may only end a command.
Before the work budgets (commit ca6f7e1), the corridor's plan changed at step 64 under
this test; with a fourfold slowdown it did not, hence ten. Since issue #13's stricter
physics the corridor makes 65 contact calls (about a minute idle, ten slowed), so the
sagittal case is now the unpeg (13 calls)."""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import pytest

from tests.paths import SCENARIOS
from vimiqp.planfile import Plan
from vimiqp.scenario.reader import load_scenario
from vimiqp.search import plan
from vimiqp.solver import SolverSession

pytestmark = pytest.mark.slow
SLOWDOWN = 10.0  # extra seconds slept per second a solve took (a machine 11x slower)


def _plan(name: str) -> Plan:
    scenario = load_scenario(SCENARIOS / name)
    options = scenario.planner.with_overrides(time_limit=600.0)
    return plan(scenario, options, np.random.default_rng(options.seed))


def _slowed(monkeypatch: pytest.MonkeyPatch) -> list[float]:
    """Make every solve take three times as long; return the list of added sleeps."""
    original = SolverSession.solve
    slept: list[float] = []

    def slow_solve(self: SolverSession, *args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        outcome = original(self, *args, **kwargs)
        pause = SLOWDOWN * (time.perf_counter() - start)
        time.sleep(pause)
        slept.append(pause)
        return outcome

    monkeypatch.setattr(SolverSession, "solve", slow_solve)
    return slept


@pytest.mark.parametrize("name", ["unpeg.yaml", "unpeg-traversal.yaml"])
def test_a_slower_solver_gives_the_same_plan(monkeypatch: pytest.MonkeyPatch,
                                             name: str) -> None:
    fast = _plan(name)
    slept = _slowed(monkeypatch)
    slow = _plan(name)
    assert sum(slept) > 0.5  # the slowdown really happened
    assert fast.status == slow.status == "solved"
    assert slow.steps == fast.steps
    assert slow.node_path == fast.node_path
    assert slow.stats.search is not None and fast.stats.search is not None
    assert slow.stats.search.cto_calls == fast.stats.search.cto_calls
    assert slow.stats.search.final_cto == fast.stats.search.final_cto
