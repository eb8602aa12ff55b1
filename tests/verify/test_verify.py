"""verify_plan: exact synthetic plans pass; each corruption fails the rule it breaks."""

from __future__ import annotations

import dataclasses
import json
import math

import pytest

from tests import synthetic_plans as sp
from vimiqp.planfile import ContactForce, FingerState, Plan
from vimiqp.scenario import Environment, ObjectShape, Pose, Scenario
from vimiqp.verify import Verification, verify_plan
from vimiqp.verify.checks import (
    CONE_TOL,
    ENV_CONTACT_TOL,
    FINGER_CLEARANCE_TOL,
    FORCE_BALANCE_TOL,
    NORMAL_ANGLE_TOL,
    PENETRATION_TOL,
    TORQUE_BALANCE_TOL,
)


def check(result: Verification, name: str):  # type: ignore[no-untyped-def]
    return next(c for c in result.checks if c.name == name)


def failed_rules(result: Verification) -> set[int]:
    return {c.rule for c in result.failures}


def failed_checks(result: Verification) -> set[str]:
    return {c.name for c in result.failures}


@pytest.mark.parametrize("build", sp.ALL_PLANS.values(), ids=sp.ALL_PLANS.keys())
def test_exact_synthetic_plans_pass(build) -> None:  # type: ignore[no-untyped-def]
    result = verify_plan(build())
    assert result.passed, result.failures
    # balances, normals and dissipation hold to rounding, not merely within the tolerance
    exact = {"force balance", "torque balance", "environment normal matches geometry",
             "environment maximum dissipation", "ground force sum while sliding"}
    for c in result.checks:
        assert c.name not in exact or c.value < 1e-12, c


def test_result_is_json_ready_and_names_every_rule() -> None:
    data = json.loads(json.dumps(verify_plan(sp.block_carried()).as_dict(), allow_nan=False))
    assert data["passed"] is True
    assert {c["rule"] for c in data["checks"]} == {1, 2, 3, 4, 5}


def test_finger_force_outside_cone_fails_rule_3_only() -> None:
    result = verify_plan(sp.finger_outside_cone(sp.block_carried(), step=3))
    cone = check(result, "finger cone")
    assert not cone.passed and cone.where.startswith("step 3")
    # lift 0.49 N, squeeze 1.5 * 0.49 / 0.3 / 3 = 0.82 N: tangential excess 0.49 - 0.3 * 0.82
    assert cone.value == pytest.approx(0.5 * sp.MASS * sp.G * (1 - 0.5), rel=1e-9)
    assert failed_rules(result) == {3}


def test_finger_off_its_facet_fails_rule_3() -> None:
    result = verify_plan(sp.finger_off_facet(sp.block_carried(), step=3, gap=0.01))
    on_facet = check(result, "finger on facet")
    assert not on_facet.passed
    assert on_facet.value == pytest.approx(0.01)
    assert on_facet.where == "step 3, finger 0"


def test_sticking_finger_that_slides_fails_rule_3_only() -> None:
    result = verify_plan(sp.sticking_drift(sp.block_carried(), from_step=4, slide=1e-3))
    sticking = check(result, "finger sticking")
    assert sticking.value == pytest.approx(1e-3) and sticking.where == "steps 3-4, finger 0"
    assert failed_rules(result) == {3}


def test_block_sunk_into_the_floor_fails_rule_2_with_its_depth() -> None:
    result = verify_plan(sp.sunk(sp.block_resting_on_floor(), depth=0.005))
    penetration = check(result, "penetration")
    assert penetration.value == pytest.approx(0.005, abs=1e-9)
    assert 2 in failed_rules(result) and 1 not in failed_rules(result)


def test_touching_the_floor_is_not_penetration() -> None:
    assert check(verify_plan(sp.block_resting_on_floor()), "penetration").value == 0.0


def test_removed_floor_force_leaves_half_the_weight_unbalanced() -> None:
    result = verify_plan(sp.force_removed(sp.block_resting_on_floor(), step=2))
    force = check(result, "force balance")
    assert force.value == pytest.approx(0.5) and force.where == "step 2"
    # the remaining corner force at 0.1 m from the centre: torque m g / 2 * 0.1 / (m g * 0.1414)
    assert check(result, "torque balance").value == pytest.approx(0.05 / math.hypot(0.1, 0.1))
    assert 5 in failed_rules(result)


def test_wrong_goal_fails_rule_1() -> None:
    result = verify_plan(sp.wrong_goal(sp.block_carried(), offset=0.1))
    endpoint = check(result, "endpoint position")
    assert endpoint.value == pytest.approx(0.1) and endpoint.where.startswith("goal")
    assert failed_rules(result) == {1}


def test_ground_force_not_opposing_motion_fails_rule_4_only() -> None:
    result = verify_plan(sp.ground_not_opposing(sp.block_pushed_traversal(), angle=0.1))
    opposing = check(result, "ground force opposes motion")
    assert opposing.value == pytest.approx(0.1) and opposing.where.startswith("step 3")
    assert failed_rules(result) == {4}


def test_ground_friction_above_mu_m_g_fails_rule_4() -> None:
    plan = sp.block_pushed_traversal()
    doubled = dataclasses.replace(plan, friction_ground=plan.friction_ground / 2)  # type: ignore[operator]
    total = check(verify_plan(doubled), "ground force sum")
    assert not total.passed
    assert total.value == pytest.approx(0.15 * sp.MASS * sp.G)  # 0.3 m g used, 0.15 m g allowed


def test_pulling_environment_force_fails_the_cone() -> None:
    plan = sp.block_resting_on_floor()
    steps = list(plan.steps)
    pull = ContactForce(point=(-0.1, 0.0), force=(0.0, -0.2), normal=(0.0, 1.0))
    rest = steps[1].environment_forces[1:]
    steps[1] = dataclasses.replace(steps[1], environment_forces=(pull, *rest))
    cone = check(verify_plan(dataclasses.replace(plan, steps=tuple(steps))), "environment cone")
    assert cone.value == pytest.approx(0.2) and cone.value > CONE_TOL


def test_idle_finger_inside_the_object_fails_rule_3() -> None:
    plan = sp.block_resting_on_floor()
    steps = list(plan.steps)
    inside = FingerState(position=(0.0, 0.15), force=(0.0, 0.0), facet=None)
    steps[0] = dataclasses.replace(steps[0], fingers=(inside, steps[0].fingers[1]))
    clearance = check(verify_plan(dataclasses.replace(plan, steps=tuple(steps))),
                      "idle finger clearance")
    assert clearance.value == pytest.approx(0.05) and clearance.where == "step 0, finger 0"


def test_penetration_between_steps_is_caught() -> None:
    """A jump across an obstacle: both endpoints free, the straight path goes through it."""
    plan = sp.block_resting_on_floor(steps=2)
    wall = ((-0.02, 0.0), (0.02, 0.0), (0.02, 0.5), (-0.02, 0.5))
    left, right = (-0.3, 0.1, 0.0), (0.3, 0.1, 0.0)
    steps = (dataclasses.replace(plan.steps[0], pose=left, environment_forces=()),
             dataclasses.replace(plan.steps[1], pose=right, environment_forces=()))
    jumped = dataclasses.replace(plan, obstacles=(wall,), steps=steps, start=left, goal=right)
    penetration = check(verify_plan(jumped), "penetration")
    assert penetration.where.startswith("between steps 0 and 1")
    assert penetration.value > PENETRATION_TOL


def test_unsolved_plan_passes_only_without_steps() -> None:
    plan = sp.block_carried()
    empty = verify_plan(dataclasses.replace(plan, status="infeasible", steps=()))
    assert empty.passed and [c.name for c in empty.checks] == ["no steps for unsolved plan"]
    assert not verify_plan(dataclasses.replace(plan, status="timeout")).passed


def test_wrong_gravity_is_caught() -> None:
    plan = dataclasses.replace(sp.block_resting_on_floor(), gravity=(0.0, 0.0))
    result = verify_plan(plan)
    assert not check(result, "gravity of the plane").passed
    assert check(result, "force balance").value > FORCE_BALANCE_TOL


def _scenario_of(plan: Plan, **changes: object) -> Scenario:
    base = Scenario(
        name=plan.scenario, plane=plan.plane,  # type: ignore[arg-type]
        object=ObjectShape(vertices=plan.object.vertices, mass=plan.object.mass),
        environment=Environment(boundary=plan.boundary, obstacles=plan.obstacles),
        start=Pose(*plan.start), goal=Pose(*plan.goal))
    return dataclasses.replace(base, **changes)  # type: ignore[arg-type]


def test_plan_matches_its_scenario() -> None:
    plan = sp.block_carried()
    result = verify_plan(plan, _scenario_of(plan))
    assert result.passed and check(result, "matches scenario").rule == 0
    # vertices listed from another corner are the same outline
    rotated = plan.object.vertices[2:] + plan.object.vertices[:2]
    shifted = _scenario_of(plan, object=ObjectShape(vertices=rotated, mass=sp.MASS))
    assert verify_plan(plan, shifted).passed


def test_plan_of_another_scenario_fails_rule_0() -> None:
    plan = sp.block_carried()
    moved_goal = _scenario_of(plan, goal=Pose(0.0, 0.44, math.radians(1.0)))
    match = check(verify_plan(plan, moved_goal), "matches scenario")
    assert not match.passed and match.where == "goal"
    assert match.value == pytest.approx(math.radians(1.0))


def test_frames_rotate_counter_clockwise() -> None:
    """Turned by +90 degrees, body facet 2 (top) faces world left and facet 0 world right."""
    plan = sp.block_carried()
    quarter = math.pi / 2

    def turned(step):  # type: ignore[no-untyped-def]
        left, right = step.fingers
        return dataclasses.replace(step, pose=(*step.pose[:2], quarter),
                                   fingers=(dataclasses.replace(left, facet=2),
                                            dataclasses.replace(right, facet=0)))

    steps = tuple(turned(s) for s in plan.steps)
    good = dataclasses.replace(plan, steps=steps, start=steps[0].pose, goal=steps[-1].pose)
    assert verify_plan(good).passed
    # the mirror assignment (what a clockwise rotation would give) puts fingers on far facets
    mirrored = tuple(dataclasses.replace(s, fingers=(
        dataclasses.replace(s.fingers[0], facet=0), dataclasses.replace(s.fingers[1], facet=2)))
        for s in steps)
    on_facet = check(verify_plan(dataclasses.replace(good, steps=mirrored)), "finger on facet")
    assert on_facet.value == pytest.approx(0.2)


# --- issue 13: the verifier's blind spots --------------------------------------------------

EXPLOITS = {
    "(a) traversal slide without ground forces": (
        lambda: sp.no_ground_friction(sp.block_pushed_traversal()),
        "ground force sum while sliding", 1.0, "step 1"),
    "(b) floor friction pushes forward, then slides free": (
        lambda: sp.friction_pushes_forward(sp.block_slid_on_floor()),
        # the back corner at step 1, load N = (m g + F) / 2 with F = m 1 m/s^2: its forward
        # friction F N / (m g) plus the missing mu N
        "environment maximum dissipation",
        (0.1 / (sp.MASS * sp.G) + sp.MU_ENV) * (sp.MASS * sp.G + 0.1) / 2,
        "step 1, environment force 0"),
    "(c) finger between the block and the floor": (
        lambda: sp.finger_under_block(sp.block_resting_on_floor()),
        "finger in free space", 1e-3, "step 0, finger 0"),
    "(d) floor normal tilted 40 degrees": (
        sp.tilted_floor_normals, "environment normal matches geometry", math.radians(40),
        "step 0, environment force 0"),
    "(e) facet change in contact": (
        lambda: sp.facet_change_in_contact(sp.block_regrasped_on_floor()),
        "finger facet change", 1.0, "steps 2-3, finger 0 (facet 2 to 1)"),
}


@pytest.mark.parametrize("case", EXPLOITS.values(), ids=EXPLOITS.keys())
def test_each_exploit_fails_its_own_rule_alone(case) -> None:  # type: ignore[no-untyped-def]
    build, name, value, where = case
    result = verify_plan(build())
    assert failed_checks(result) == {name}
    found = check(result, name)
    assert found.value == pytest.approx(value, rel=1e-9) and found.where == where


def test_every_new_check_is_reported() -> None:
    names = {c.name for c in verify_plan(sp.block_pushed_traversal()).checks}
    assert {"environment normal matches geometry", "environment maximum dissipation",
            "ground force sum while sliding", "finger in free space", "finger facet change",
            "idle finger sweep outside object", "idle finger sweep in free space"} <= names


def test_floor_force_off_the_object_fails_the_contact_distance_alone() -> None:
    """1 mm off the corners: within the old 5 mm tolerance, not within 1e-4 m."""
    result = verify_plan(sp.floor_points_off_the_corners(sp.block_resting_on_floor(), 1e-3))
    assert failed_checks(result) == {"environment contact"}
    assert check(result, "environment contact").value == pytest.approx(1e-3)
    assert check(result, "environment contact").threshold == ENV_CONTACT_TOL == 1e-4


def test_torque_residual_of_1e_5_fails_alone() -> None:
    """The balances the project promises hold to 1e-6 of m g R: 1e-5 m g R fails (it
    passed the thresholds of before, 0.05 and then 1e-3)."""
    result = verify_plan(sp.torque_off(sp.block_resting_on_floor(), step=2, residual=1e-5))
    assert failed_checks(result) == {"torque balance"}
    torque = check(result, "torque balance")
    assert torque.value == pytest.approx(1e-5) and torque.where == "step 2"
    assert torque.threshold == TORQUE_BALANCE_TOL == 1e-6


def test_force_residual_of_1e_5_fails_alone() -> None:
    """Forces 1e-5 of the weight too large (the old threshold was 1 %): the force balance
    fails, nothing else; the exact plan's residual is rounding only."""
    exact = verify_plan(sp.block_resting_on_floor())
    assert exact.passed and check(exact, "force balance").value < 1e-12
    result = verify_plan(sp.weight_off(sp.block_resting_on_floor(), step=2, residual=1e-5))
    assert failed_checks(result) == {"force balance"}
    force = check(result, "force balance")
    assert force.value == pytest.approx(1e-5) and force.where == "step 2"
    assert force.threshold == FORCE_BALANCE_TOL == 1e-6


def test_world_corner_on_a_facet_takes_the_facet_normal() -> None:
    """The leaning block's ledge force declares the step's (0, 1), 20 degrees from the
    bottom facet's inward normal, with its force still in that cone: fails alone."""
    assert verify_plan(sp.block_leaning_on_step()).passed
    result = verify_plan(sp.ledge_takes_the_step_normal(sp.block_leaning_on_step()))
    assert failed_checks(result) == {"environment normal matches geometry"}
    normal = check(result, "environment normal matches geometry")
    assert normal.value == pytest.approx(sp.LEAN) and normal.where.endswith("force 1")


def _with_corner_contact(normal: tuple[float, float]) -> Plan:
    """The block in the box's corner with one more, zero, environment force at that corner."""
    plan = sp.block_resting_on_floor(x=-0.4)
    extra = ContactForce(point=(-0.5, 0.0), force=(0.0, 0.0), normal=normal)
    return dataclasses.replace(plan, steps=tuple(
        dataclasses.replace(s, environment_forces=(*s.environment_forces, extra))
        for s in plan.steps))


def test_vertex_on_a_world_corner_allows_the_cone_between_the_normals() -> None:
    """The block's corner in the box's corner: floor (0, 1) and wall (1, 0) span the cone."""
    half = math.sqrt(0.5)
    assert verify_plan(_with_corner_contact((half, half))).passed
    assert verify_plan(_with_corner_contact((1.0, 0.0))).passed
    below = (math.cos(math.radians(-30)), math.sin(math.radians(-30)))
    result = verify_plan(_with_corner_contact(below))
    assert failed_checks(result) == {"environment normal matches geometry"}
    assert check(result, "environment normal matches geometry").value == pytest.approx(
        math.radians(30))


def test_normal_within_the_angle_tolerance_passes() -> None:
    tilt = 0.8 * NORMAL_ANGLE_TOL
    plan = sp.block_resting_on_floor()
    tilted = tuple(dataclasses.replace(s, environment_forces=tuple(
        dataclasses.replace(c, normal=(-math.sin(tilt), math.cos(tilt)))
        for c in s.environment_forces)) for s in plan.steps)
    result = verify_plan(dataclasses.replace(plan, steps=tilted))
    assert result.passed
    assert check(result, "environment normal matches geometry").value == pytest.approx(tilt)


def test_zero_force_at_a_sliding_contact_is_inactive() -> None:
    """An extra contact with no force under the sliding block dissipates nothing: fine."""
    plan = sp.block_slid_on_floor()
    steps = tuple(dataclasses.replace(s, environment_forces=(
        *s.environment_forces,
        ContactForce(point=s.environment_forces[1].point, force=(0.0, 0.0), normal=(0.0, 1.0))))
        for s in plan.steps)
    assert verify_plan(dataclasses.replace(plan, steps=steps)).passed


def test_sticking_table_support_exempts_the_sliding_total() -> None:
    """The spun block's centre sticks, so its total friction is 0.8 mu m g, rightly; left out
    of the file, every listed point slides and the total must be mu m g."""
    assert verify_plan(sp.block_spun_on_table()).passed
    result = verify_plan(sp.block_spun_on_table(support_at_centre=False))
    assert failed_checks(result) == {"ground force sum while sliding"}
    assert check(result, "ground force sum while sliding").value == pytest.approx(0.2)


def test_idle_finger_through_the_object_fails_the_sweep_alone() -> None:
    result = verify_plan(sp.idle_finger_through_object(sp.block_resting_on_floor(), step=3))
    assert failed_checks(result) == {"idle finger sweep outside object"}
    sweep = check(result, "idle finger sweep outside object")
    assert sweep.value == pytest.approx(sp.HALF) and sweep.where == (
        "between steps 2 and 3, finger 0")


def test_idle_finger_through_a_wall_fails_the_sweep_alone() -> None:
    result = verify_plan(sp.idle_finger_through_wall(sp.block_resting_on_floor(), step=3))
    assert failed_checks(result) == {"idle finger sweep in free space"}
    sweep = check(result, "idle finger sweep in free space")
    # the pillar is 3 cm wide: its middle is 1.5 cm deep, sampled every 2 mm or less
    assert 0.013 < sweep.value <= 0.015 and sweep.where == "between steps 2 and 3, finger 1"


def test_idle_finger_sweep_turns_the_object_with_theta() -> None:
    """A finger still 2 cm right of the square while it turns a quarter: at 45 degrees the
    finger is 0.12 / sqrt(2) = 0.085 m from both centre lines, 1.5 cm inside. Not exact
    physics: only the sweep is checked."""
    plan = sp.block_resting_on_floor(steps=2)
    finger = FingerState(position=(0.12, sp.HALF), force=(0.0, 0.0), facet=None)
    steps = tuple(dataclasses.replace(s, pose=(0.0, 0.3, angle), environment_forces=(),
                                      fingers=(dataclasses.replace(finger, position=(
                                          0.12, 0.3)), s.fingers[1]))
                  for s, angle in zip(plan.steps, (0.0, math.pi / 2), strict=True))
    turned = dataclasses.replace(plan, steps=steps, start=steps[0].pose, goal=steps[1].pose)
    sweep = check(verify_plan(turned), "idle finger sweep outside object")
    assert sweep.value == pytest.approx(sp.HALF - 0.12 / math.sqrt(2), abs=1e-3)
    assert sweep.value > FINGER_CLEARANCE_TOL
