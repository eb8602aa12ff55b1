"""The final cost J over the whole plan (issue #16 item 3, ``vimiqp.search.plan_cost``).

A given motion of the 0.2 m square (lifted off the floor, carried 0.4 m to the right in
the air) is solved by ``plan_contacts`` as the search solves a sampled motion, in
windows; the whole plan's J is then lowered from the stitched contacts. J is recomputed
here from the plan file alone (forces, finger accelerations, the friction-cone margin),
and the plan must keep every physics rule of ``verify``.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import pytest

from tests.scenes import square_scenario
from vimiqp.contact import ContactSolution, block_lower_bound, build_problem, solve_cto
from vimiqp.contact.cost import solution_cost
from vimiqp.geometry.polygons import to_world
from vimiqp.motion.sampling import knots
from vimiqp.planfile import Plan, read_plan, write_plan
from vimiqp.scenario import Pose, Scenario
from vimiqp.search.forward import plan_contacts
from vimiqp.search.trajectory import (
    plan_contact_points,
    plan_from_trajectory,
    trajectory_from_plan,
)
from vimiqp.verify import verify_plan

REST, UP, AWAY = (0.0, 0.1, 0.0), (0.0, 0.3, 0.0), (0.4, 0.3, 0.0)


def _carry() -> tuple[Scenario, list[np.ndarray]]:
    """The square's lift and carry, each leg after ``dwell_steps`` of rest; the goal is
    where it ends (held in the air)."""
    scenario = dataclasses.replace(square_scenario(), goal=Pose(*AWAY))
    o = scenario.planner
    legs = [np.vstack([[REST] * o.dwell_steps, knots([REST, UP], o)]),
            np.vstack([[UP] * o.dwell_steps, knots([UP, AWAY], o)])]
    return scenario, legs


def _plan_cost(plan: Plan, scenario: Scenario) -> float:
    """J of a plan file (Sec. IV-C, the weights of ``scenario.planner``): squared finger
    forces, squared finger accelerations by second differences from step 2 on, minus
    the margin of each touching finger's force to its cone's edge."""
    o, mu = scenario.planner, scenario.friction.finger
    body = np.asarray(scenario.object.vertices, dtype=float)
    forces = np.array([[f.force for f in s.fingers] for s in plan.steps])
    positions = np.array([[f.position for f in s.fingers] for s in plan.steps])
    acc = (positions[2:] - 2 * positions[1:-1] + positions[:-2]) / o.dt**2
    margin = 0.0
    for step in plan.steps:
        world = to_world(body, step.pose)
        for finger in step.fingers:
            if finger.facet is None:
                continue
            a, b = world[finger.facet], world[(finger.facet + 1) % len(world)]
            tangent = (b - a) / np.linalg.norm(b - a)
            normal = np.array([-tangent[1], tangent[0]])  # into the object (CCW polygon)
            fn, ft = np.asarray(finger.force) @ normal, np.asarray(finger.force) @ tangent
            margin += max((mu * fn - abs(ft)) / math.sqrt(1 + mu * mu), 0.0)
    return float(o.weight_force * np.sum(forces**2) + o.weight_acceleration * np.sum(acc**2)
                 - o.weight_margin * margin)


@pytest.fixture(scope="module")
def carried() -> tuple[Scenario, Plan]:
    scenario, legs = _carry()
    return scenario, plan_contacts(scenario, legs, scenario.planner)


@pytest.mark.slow
def test_whole_plan_cost_is_lower_and_recomputes_from_the_plan(carried) -> None:  # type: ignore[no-untyped-def]
    """The stitched plan's J falls, and the J the plan reports is the J of its steps."""
    scenario, plan = carried
    assert plan.status == "solved", plan.message
    final = plan.stats.search.final_cto if plan.stats.search else None
    assert final is not None and final.whole_plan and final.improved
    assert final.steps == len(plan.steps)
    assert final.start_objective is not None and final.objective is not None
    assert final.objective < final.start_objective
    assert final.objective == pytest.approx(_plan_cost(plan, scenario), rel=1e-6)


@pytest.mark.slow
def test_whole_plan_cost_keeps_exact_physics(carried) -> None:  # type: ignore[no-untyped-def]
    """Every rule of ``verify``: touching forces, balances to 1e-6 m g R, Coulomb."""
    scenario, plan = carried
    verification = verify_plan(plan, scenario)
    assert verification.passed, [c for c in verification.checks if not c.passed]


@pytest.mark.slow
def test_without_whole_plan_cost_the_last_window_has_the_cost() -> None:
    """``plan_cost`` off: today's final call, the cost over the last window only."""
    scenario, legs = _carry()
    plan = plan_contacts(scenario, legs, scenario.planner.with_overrides(plan_cost=False))
    final = plan.stats.search.final_cto if plan.stats.search else None
    assert plan.status == "solved" and final is not None and not final.whole_plan
    assert final.gap is not None and final.gap <= scenario.planner.mip_gap


@pytest.mark.slow
def test_solution_cost_is_the_models_J_at_its_optimum() -> None:
    """``solution_cost`` (arrays only) equals the cost call's own J: a proven 20-step lift."""
    lift = np.array([[0.0, 0.4 + 0.01 * k, 0.0] for k in range(20)])
    problem = build_problem(square_scenario(), lift, square_scenario().planner, with_cost=True)
    best = solve_cto(problem, 600.0)
    assert best.status == "feasible" and best.solution is not None and best.objective is not None
    assert solution_cost(problem, best.solution) == pytest.approx(best.objective, abs=1e-6)


@pytest.mark.slow
def test_a_block_bound_is_below_the_plans_J_and_recorded(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """``plan_cost_bound_steps``: the whole plan's J gets a proven lower bound from blocks
    of steps, no higher than J, its gap (J - bound) / J, and the plan file says so."""
    scenario, legs = _carry()
    plan = plan_contacts(scenario, legs, scenario.planner.with_overrides(plan_cost_bound_steps=5))
    final = plan.stats.search.final_cto if plan.stats.search else None
    assert plan.status == "solved" and final is not None and final.objective is not None
    assert final.lower_bound is not None and final.lower_bound <= final.objective
    assert final.gap == pytest.approx((final.objective - final.lower_bound) / final.objective)
    assert final.bound_block_steps == 5
    assert read_plan(write_plan(plan, tmp_path / "plan.json")).stats == plan.stats


def _solution_of(plan: Plan, scenario: Scenario, first: int, end: int) -> ContactSolution:
    """Steps first..end-1 of a plan file as a contact solution (each touching finger's
    contact point s recovered from its position on its facet)."""
    steps = plan.steps[first:end]
    s = plan_contact_points(plan)[first:end].T
    positions = np.array([[f.position for f in step.fingers] for step in steps])
    forces = np.array([[f.force for f in step.fingers] for step in steps])
    facets = np.array([[-1 if f.facet is None else f.facet for f in step.fingers]
                       for step in steps])
    empty = np.zeros((0, 2))
    return ContactSolution(first, positions.transpose(1, 0, 2), forces.transpose(1, 0, 2),
                           facets.T, s, empty, empty)


@pytest.mark.slow
def test_a_plan_read_back_as_a_trajectory_gives_the_same_plan(carried) -> None:  # type: ignore[no-untyped-def]
    """``trajectory_from_plan`` inverts ``plan_from_trajectory``, and each touching
    finger's recovered contact point puts it on its facet."""
    scenario, plan = carried
    again = plan_from_trajectory(scenario, trajectory_from_plan(plan), plan.status,
                                 plan.message, plan.stats, plan.node_path)
    assert again.steps == plan.steps
    body = np.asarray(scenario.object.vertices, dtype=float)
    touching = 0
    for step, points in zip(plan.steps, plan_contact_points(plan), strict=True):
        world = to_world(body, step.pose)
        for finger, s in zip(step.fingers, points, strict=True):
            if finger.facet is None:
                continue
            touching += 1
            a, b = world[finger.facet], world[(finger.facet + 1) % len(world)]
            assert 0.0 <= s <= 1.0
            assert np.linalg.norm(a + s * (b - a) - np.asarray(finger.position)) < 1e-4
    assert touching > 0


@pytest.mark.slow
def test_each_block_bound_is_below_the_plans_own_J_over_its_steps(carried) -> None:  # type: ignore[no-untyped-def]
    """The plan restricted to a block is one solution of that block's relaxation, so the
    block's proven bound can be no higher than the plan's J over those steps (the
    acceleration terms reaching back over the block's start left out on both sides)."""
    scenario, plan = carried
    poses = np.array([step.pose for step in plan.steps])
    whole = build_problem(scenario, poses, scenario.planner, with_cost=True)
    bound = block_lower_bound(scenario, whole, 7, time.perf_counter() + 600.0)
    assert bound.status == "bounded" and len(bound.blocks) == math.ceil(len(poses) / 7)
    for block in bound.blocks:
        own = build_problem(scenario, poses[:block.end], scenario.planner,
                            first_step=block.first, with_cost=True)
        plans_j = solution_cost(own, _solution_of(plan, scenario, block.first, block.end))
        assert block.bound is not None and block.bound <= plans_j + 1e-6 * max(1.0, plans_j)
