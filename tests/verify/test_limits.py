"""Rule 6, the finger limits: an exact plan with every limit passes; moving its free finger
breaks one limit at a time and fails that check alone; the plan file keeps the limits and
rule 0 compares them with the scenario's."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from tests import synthetic_plans as sp
from vimiqp.finger_limits import FingerLimits, FingerOrder
from vimiqp.planfile import Plan, plan_from_dict, plan_to_dict
from vimiqp.scenario import Environment, Fingers, ObjectShape, Pose, Scenario
from vimiqp.verify import Verification, verify_plan
from vimiqp.verify.checks import SPEED_TOL, WORKSPACE_TOL
from vimiqp.verify.geometry import segment_excursion

RULE_6 = {"finger in workspace", "finger speed", "finger separation", "finger order"}
STEPS = range(5)  # regrasped_with_limits has steps 0..4; its finger 1 waits at (-0.3, 0.2)


def check(result: Verification, name: str):  # type: ignore[no-untyped-def]
    return next(c for c in result.checks if c.name == name)


def failed_checks(result: Verification) -> set[str]:
    return {c.name for c in result.failures}


def finger_1_at(positions: list[tuple[float, float]]) -> Plan:
    return sp.move_idle_finger(sp.regrasped_with_limits(), 1, positions)


def test_exact_plan_with_limits_passes_every_rule() -> None:
    result = verify_plan(sp.regrasped_with_limits())
    assert result.passed, result.failures
    assert RULE_6 <= {c.name for c in result.checks}
    assert {c.rule for c in result.checks if c.name in RULE_6} == {6}
    speed = check(result, "finger speed")  # finger 0 lets go: 2 cm right and up in 0.1 s
    assert speed.value == pytest.approx(0.2 * math.sqrt(2)) and speed.where == "steps 1-2, finger 0"
    assert speed.threshold == pytest.approx(1.5 * 0.2 * math.sqrt(2) + SPEED_TOL / sp.DT)


@pytest.mark.parametrize("build", sp.ALL_PLANS.values(), ids=sp.ALL_PLANS.keys())
def test_every_exact_plan_meets_limits_made_for_it(build) -> None:  # type: ignore[no-untyped-def]
    result = verify_plan(sp.with_limits(build()))
    assert result.passed, result.failures


def test_plan_without_limits_gets_no_rule_6_check() -> None:
    names = {c.name for c in verify_plan(sp.block_regrasped_on_floor()).checks}
    assert not names & RULE_6


def test_only_the_limits_set_are_checked() -> None:
    plan = sp.regrasped_with_limits()
    speed_only = dataclasses.replace(plan, finger_limits=FingerLimits(max_speed=1.0))
    names = {c.name for c in verify_plan(speed_only).checks}
    assert names & RULE_6 == {"finger speed"}


# --- one corruption per limit: finger 1 moves while free, rules 1-5 do not notice -----------

def test_finger_leaving_its_workspace_fails_alone() -> None:
    """Finger 1 drifts up 1.5 cm per step: at step 4 it is 1 cm above its box (top 0.25 m)."""
    result = verify_plan(finger_1_at([(-0.3, 0.2 + 0.015 * i) for i in STEPS]))
    assert failed_checks(result) == {"finger in workspace"}
    inside = check(result, "finger in workspace")
    assert inside.value == pytest.approx(0.01, abs=1e-12)
    assert inside.where in ("step 4, finger 1", "between steps 3 and 4, finger 1")


def test_finger_moving_too_fast_fails_alone() -> None:
    """Finger 1 jumps 4.5 cm up between steps 2 and 3: 0.45 m/s, above 0.424 m/s."""
    result = verify_plan(finger_1_at([(-0.3, 0.2)] * 3 + [(-0.3, 0.245)] * 2))
    assert failed_checks(result) == {"finger speed"}
    speed = check(result, "finger speed")
    assert speed.value == pytest.approx(0.45) and speed.where == "steps 2-3, finger 1"


def test_speed_tolerance_is_a_micrometre_per_step() -> None:
    """At max_speed exactly the plan passes; SPEED_TOL more travel still does, 2 SPEED_TOL not."""
    plan = sp.regrasped_with_limits()
    fastest = 0.2 * math.sqrt(2)  # finger 0's release, m/s
    for extra, passes in ((0.0, True), (0.5 * SPEED_TOL, True), (2 * SPEED_TOL, False)):
        limit = fastest - extra / sp.DT
        limits = dataclasses.replace(plan.finger_limits, max_speed=limit)
        result = verify_plan(dataclasses.replace(plan, finger_limits=limits))
        assert check(result, "finger speed").passed is passes, extra


def test_fingers_too_close_fail_alone() -> None:
    """Finger 1 closes in 5 mm per step: 0.38 m from finger 0 at step 4, 1 cm under 0.39."""
    result = verify_plan(finger_1_at([(-0.3 + 0.005 * i, 0.2) for i in STEPS]))
    assert failed_checks(result) == {"finger separation"}
    separation = check(result, "finger separation")
    assert separation.value == pytest.approx(0.01) and separation.where == (
        "step 4, fingers 0 and 1")


def test_fingers_too_far_apart_fail_alone() -> None:
    """Finger 1 backs off 1 cm per step; worst at step 2, finger 0 released at (0.12, 0.22)."""
    plan = finger_1_at([(-0.3 - 0.01 * i, 0.2) for i in STEPS])
    result = verify_plan(plan)
    assert failed_checks(result) == {"finger separation"}
    separation = check(result, "finger separation")
    high = sp.regrasped_with_limits().finger_limits.separation[1]  # type: ignore[index]
    assert separation.value == pytest.approx(math.hypot(0.44, 0.02) - high)
    assert separation.where == "step 2, fingers 0 and 1"


def test_fingers_swapped_across_the_order_axis_fail_alone() -> None:
    """The same motion with the fingers' numbers swapped (workspaces too): finger 0 is now
    the left one, 0.42 m (step 2) beyond finger 1 along the axis (-1, 0), slack 0.05 m."""
    plan = sp.regrasped_with_limits()
    steps = tuple(dataclasses.replace(s, fingers=s.fingers[::-1]) for s in plan.steps)
    limits = plan.finger_limits
    swapped = dataclasses.replace(
        plan, steps=steps,
        finger_limits=dataclasses.replace(limits, workspaces=limits.workspaces[::-1]))  # type: ignore[index]
    result = verify_plan(swapped)
    assert failed_checks(result) == {"finger order"}
    order = check(result, "finger order")
    assert order.value == pytest.approx(0.42 - 0.05) and order.where == "step 2, fingers 0 and 1"


L_SHAPE = ((-0.32, 0.18), (-0.26, 0.18), (-0.26, 0.20), (-0.30, 0.20), (-0.30, 0.24),
           (-0.32, 0.24))  # arms 2 cm wide; the notch's corner at (-0.30, 0.20)


def test_move_across_the_notch_of_an_l_shaped_workspace_fails() -> None:
    """Both knots are in the L, the straight move between them cuts its notch: 1 cm out
    at the middle, where it passes (-0.29, 0.21)."""
    plan = sp.move_idle_finger(sp.regrasped_with_limits(), 1,
                               [(-0.31, 0.23)] * 3 + [(-0.27, 0.19)] * 2)
    box = sp.with_limits(plan).finger_limits.workspaces[0]  # type: ignore[index]
    l_plan = sp.with_limits(plan, order_axis=(-1.0, 0.0), workspaces=(box, L_SHAPE))
    result = verify_plan(l_plan)
    assert failed_checks(result) == {"finger in workspace"}
    inside = check(result, "finger in workspace")
    assert inside.value == pytest.approx(0.01) and inside.where == (
        "between steps 2 and 3, finger 1")
    hull = tuple(Polygon(L_SHAPE).convex_hull.exterior.coords)[:-1]
    assert verify_plan(sp.with_limits(plan, order_axis=(-1.0, 0.0),
                                      workspaces=(box, hull))).passed


def test_malformed_limits_fail_their_check_with_a_reason() -> None:
    plan = sp.regrasped_with_limits()
    limits = plan.finger_limits

    def verified(**changes: object) -> Verification:
        return verify_plan(dataclasses.replace(
            plan, finger_limits=dataclasses.replace(limits, **changes)))  # type: ignore[arg-type]

    one = verified(workspaces=limits.workspaces[:1])  # type: ignore[index]
    assert failed_checks(one) == {"finger in workspace"}
    assert check(one, "finger in workspace").where == (
        "fingers.workspace: 1 polygon for 2 fingers, one per finger needed")
    bow_tie = ((0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0))
    crossed = verified(workspaces=(limits.workspaces[0], bow_tie))  # type: ignore[index]
    assert check(crossed, "finger in workspace").where.startswith(
        "fingers.workspace[1]: not a simple polygon")
    long_axis = verified(order=FingerOrder(axis=(-2.0, 0.0), slack=0.05))
    assert failed_checks(long_axis) == {"finger order"}
    assert "not a unit vector" in check(long_axis, "finger order").where


@pytest.mark.slow
def test_segment_excursion_is_the_largest_distance_along_the_segment() -> None:
    """Random star-shaped (so simple, mostly non-convex) polygons and segments: the exact
    figure is at least every sample's distance and within half a sample spacing of them."""
    rng = np.random.default_rng(15)
    for _ in range(40):
        n = int(rng.integers(3, 10))
        angles = np.sort(rng.uniform(0, 2 * math.pi, n))
        radii = rng.uniform(0.3, 1.0, n)
        region = Polygon(np.column_stack([radii * np.cos(angles), radii * np.sin(angles)]))
        if not region.is_valid:
            continue
        a, b = rng.uniform(-1.5, 1.5, 2), rng.uniform(-1.5, 1.5, 2)
        exact = segment_excursion(region, a, b)
        s = np.linspace(0.0, 1.0, 20001)[:, None]
        sampled = float(shapely.distance(region, shapely.points(a + s * (b - a))).max())
        assert sampled <= exact + 1e-12
        assert exact <= sampled + 0.5 * float(np.linalg.norm(b - a)) / 20000 + 1e-12
    square = Polygon([(0, 0), (1, 0), (1, 1), (0, 1)])
    assert segment_excursion(square, np.array([0.2, 0.5]), np.array([0.8, 0.5])) == 0.0
    assert segment_excursion(square, np.array([1.0, 0.0]), np.array([1.0, 1.0])) == 0.0
    assert segment_excursion(square, np.array([0.0, 2.0]), np.array([1.0, 2.0])) == 1.0
    assert segment_excursion(square, np.array([-1.0, 2.0]), np.array([2.0, 2.0])) == math.sqrt(2)
    assert WORKSPACE_TOL == 1e-6


# --- the plan file and rule 0 --------------------------------------------------------------

def test_plan_file_keeps_the_limits() -> None:
    plan = sp.regrasped_with_limits()
    data = json.loads(json.dumps(plan_to_dict(plan), allow_nan=False))
    assert set(data["fingers"]) == {"robot", "workspace", "max_speed", "separation", "order"}
    back = plan_from_dict(data)
    assert back.finger_limits == plan.finger_limits
    assert verify_plan(back).passed


def _scenario_of(plan: Plan, limits: FingerLimits) -> Scenario:
    return Scenario(
        name=plan.scenario, plane=plan.plane,  # type: ignore[arg-type]
        object=ObjectShape(vertices=plan.object.vertices, mass=plan.object.mass),
        environment=Environment(boundary=plan.boundary, obstacles=plan.obstacles),
        start=Pose(*plan.start), goal=Pose(*plan.goal), fingers=Fingers(limits=limits))


def test_rule_0_compares_the_limits_with_the_scenario() -> None:
    plan = sp.regrasped_with_limits()
    limits = plan.finger_limits
    assert verify_plan(plan, _scenario_of(plan, limits)).passed
    speed = limits.max_speed or 0.0
    close = dataclasses.replace(limits, max_speed=speed + 1e-12)
    assert verify_plan(plan, _scenario_of(plan, close)).passed
    off = check(verify_plan(plan, _scenario_of(plan, dataclasses.replace(
        limits, max_speed=speed + 1e-6))), "matches scenario")
    assert not off.passed and off.where == "fingers.max_speed"
    assert off.value == pytest.approx(1e-6)
    other = check(verify_plan(plan, _scenario_of(plan, dataclasses.replace(
        limits, robot="yumi"))), "matches scenario")
    assert not other.passed and other.where == "fingers.robot: plan 'synthetic', scenario 'yumi'"


def test_rule_0_fails_when_only_one_side_has_limits() -> None:
    plan = sp.regrasped_with_limits()
    unlimited = verify_plan(plan, _scenario_of(plan, FingerLimits()))
    match = check(unlimited, "matches scenario")
    assert not match.passed and match.where == "fingers.robot: set by the plan, not by the scenario"
    bare = dataclasses.replace(plan, finger_limits=FingerLimits())
    missing = check(verify_plan(bare, _scenario_of(plan, plan.finger_limits)), "matches scenario")
    assert not missing.passed
    assert missing.where == "fingers.robot: set by the scenario, missing from the plan"
    no_speed = dataclasses.replace(plan.finger_limits, max_speed=None)
    partial = check(verify_plan(plan, _scenario_of(plan, no_speed)), "matches scenario")
    assert partial.where == "fingers.max_speed: set by the plan, not by the scenario"
    assert verify_plan(bare, _scenario_of(plan, FingerLimits())).passed
