"""The whole plan's lower bound on J from blocks of steps (``vimiqp.contact.bound``).

A lower bound is only worth reporting if it is one: on a lift of the 0.2 m square whose
optimum is proven (J* = 9.5305, gap 3e-11, docs/performance.md) no block bound may exceed
J*, however the steps are cut; the blocks tile the steps; and a bound the clock ends is a
``time_limit``, not a smaller number.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from tests.scenes import square_scenario
from vimiqp.contact import block_lower_bound, build_problem, solve_cto
from vimiqp.contact.bound import BlockBound

LIFT = np.array([[0.0, 0.4 + 0.01 * k, 0.0] for k in range(20)])


@pytest.fixture(scope="module")
def optimum() -> float:
    """J* of the lift, proven by the cost call itself."""
    scenario = square_scenario()
    best = solve_cto(build_problem(scenario, LIFT, scenario.planner, with_cost=True), 600.0)
    assert best.status == "feasible" and best.objective is not None and best.gap is not None
    assert best.gap <= scenario.planner.mip_gap
    return best.objective


def _bound(steps: int) -> BlockBound:
    scenario = square_scenario()
    whole = build_problem(scenario, LIFT, scenario.planner, with_cost=True)
    return block_lower_bound(scenario, whole, steps, time.perf_counter() + 600.0)


@pytest.mark.slow
@pytest.mark.parametrize("steps", [5, 20])
def test_block_bounds_never_exceed_the_proven_optimum(optimum: float, steps: int) -> None:
    bound = _bound(steps)
    assert bound.status == "bounded" and bound.bound is not None
    assert bound.bound <= optimum * (1 + 1e-6)
    assert [(b.first, b.end) for b in bound.blocks] == \
        [(k, min(k + steps, 20)) for k in range(0, 20, steps)]
    assert all(b.bound is not None for b in bound.blocks)


@pytest.mark.slow
def test_one_block_over_the_whole_lift_is_as_tight_as_its_own_cost_call(optimum: float
                                                                         ) -> None:
    """One block of every step, with no coupling to drop, is the cost call's relaxation:
    on this lift the one-piece envelope is exact, so the bound meets J* within the gap."""
    bound = _bound(20).bound
    assert bound is not None and bound >= optimum * (1 - square_scenario().planner.mip_gap)


def test_a_bound_past_its_deadline_is_a_time_limit_not_a_number() -> None:
    scenario = square_scenario()
    whole = build_problem(scenario, LIFT, scenario.planner, with_cost=True)
    bound = block_lower_bound(scenario, whole, 5, time.perf_counter() - 1.0)
    assert (bound.status, bound.bound, bound.blocks) == ("time_limit", None, ())
