"""Hand-built plans whose physics is exact, and ways to corrupt them.

Every builder returns a :class:`vimiqp.planfile.Plan` that satisfies the rules of
plan-format.md exactly (up to float rounding), computed with plain numpy and no vimiqp
physics code, so the verifier and the renderer can be tested against known truth.

The object is always a 0.2 m square (body frame centred on its centre of mass), mass 0.1 kg,
inertia m (a^2 + b^2) / 12. Facets: 0 bottom, 1 right, 2 top, 3 left (CCW vertices).
Use: ``from tests.synthetic_plans import block_carried``.
"""

from __future__ import annotations

import dataclasses
import math

from tests.scenes import SQUARE  # the same square: half side HALF
from vimiqp.planfile import ContactForce, FingerState, Plan, PlanObject, PlanStats, Step

G = 9.81  # m/s^2
MASS = 0.1  # kg
HALF = 0.1  # m, half the side of the square
INERTIA = MASS * (2 * HALF) ** 2 * 2 / 12  # kg m^2, uniform square about its centre
DT = 0.1  # s
OFF = (0.0, 0.0)


def _square() -> PlanObject:
    return PlanObject(vertices=SQUARE, com=(0.0, 0.0), mass=MASS, inertia=INERTIA)


def _plan(name: str, plane: str, boundary: tuple[tuple[float, float], ...],
          steps: tuple[Step, ...], friction_finger: float = 0.3,
          friction_ground: float | None = None) -> Plan:
    gravity = (0.0, -G) if plane == "sagittal" else (0.0, 0.0)
    return Plan(
        scenario=name, status="solved", plane=plane, dt=DT, gravity=gravity,
        object=_square(), boundary=boundary, obstacles=(),
        friction_finger=friction_finger, friction_environment=0.5,
        friction_ground=friction_ground,
        start=steps[0].pose, goal=steps[-1].pose, steps=steps,
        stats=PlanStats(extra={"synthetic": True}), node_path=(),
    )


def block_resting_on_floor(steps: int = 5) -> Plan:
    """The square resting on the floor of a 1 m box; two floor forces carry its weight.

    Fingers are away from the object with zero force; the pose never changes.
    """
    box = ((-0.5, 0.0), (0.5, 0.0), (0.5, 1.0), (-0.5, 1.0))
    pose = (0.0, HALF, 0.0)
    half_weight = MASS * G / 2
    floor = tuple(
        ContactForce(point=(x, 0.0), force=(0.0, half_weight), normal=(0.0, 1.0))
        for x in (-HALF, HALF)
    )
    fingers = (FingerState((-0.3, 0.5), OFF, None), FingerState((0.3, 0.5), OFF, None))
    return _plan("synthetic-resting", "sagittal", box, tuple(
        Step(t=i * DT, pose=pose, fingers=fingers, environment_forces=floor)
        for i in range(steps)
    ))


def block_carried(steps: int = 8, rise: float = 0.02) -> Plan:
    """Two fingers squeeze the left and right facets and lift the square through the air.

    The square is at rest at step 0, moves ``rise`` metres up per step from step 1 on, so the
    backward second difference gives acceleration rise/dt^2 at step 1 and 0 afterwards.
    Each finger carries half of m (a + g) by friction, with normal force 1.5x the cone minimum;
    both sit at the height of the centre of mass so the torques cancel.
    """
    box = ((-0.5, 0.0), (0.5, 0.0), (0.5, 1.5), (-0.5, 1.5))
    mu = 0.3
    y = [0.3 + rise * max(i, 0) for i in range(steps)]
    out = []
    for i in range(steps):
        accel = rise / DT**2 if i == 1 else 0.0
        lift = MASS * (accel + G) / 2
        squeeze = 1.5 * lift / mu
        fingers = (
            FingerState((-HALF, y[i]), (squeeze, lift), 3),
            FingerState((HALF, y[i]), (-squeeze, lift), 1),
        )
        out.append(Step(t=i * DT, pose=(0.0, y[i], 0.0), fingers=fingers))
    return _plan("synthetic-carried", "sagittal", box, tuple(out), friction_finger=mu)


def block_pushed_traversal(steps: int = 6, speed: float = 0.1, mu_ground: float = 0.3) -> Plan:
    """Top view: one finger pushes the square along +x over a table at constant ``speed``.

    At rest at step 0 (no forces). From step 1 on the four vertices slide, each with a ground
    force mu m g / 4 against the motion (maximum dissipation); the finger on the left facet
    supplies that friction plus m * accel (accel = speed/dt at step 1, 0 afterwards).
    """
    table = ((-0.5, -0.5), (1.0, -0.5), (1.0, 0.5), (-0.5, 0.5))
    friction = mu_ground * MASS * G
    out = []
    for i in range(steps):
        x = speed * DT * i
        accel = speed / DT if i == 1 else 0.0
        push = MASS * accel + friction if i > 0 else 0.0
        ground = () if i == 0 else tuple(
            ContactForce(point=(x + vx, vy), force=(-friction / 4, 0.0)) for vx, vy in SQUARE
        )
        fingers = (
            FingerState((x - HALF, 0.0), (push, 0.0), 3),
            FingerState((-0.4, 0.4), OFF, None),
        )
        out.append(Step(t=i * DT, pose=(x, 0.0, 0.0), fingers=fingers, ground_forces=ground))
    return _plan("synthetic-pushed", "traversal", table, tuple(out), friction_ground=mu_ground)


# --- corruptions: each breaks one rule of plan-format.md ------------------------------------

def _replace_step(plan: Plan, i: int, **changes: object) -> Plan:
    steps = list(plan.steps)
    steps[i] = dataclasses.replace(steps[i], **changes)  # type: ignore[arg-type]
    return dataclasses.replace(plan, steps=tuple(steps))


def finger_outside_cone(plan: Plan, step: int = 3) -> Plan:
    """Rule 3: both fingers press with half the normal force their friction needs.

    Both normals shrink equally, so the horizontal balance still holds.
    """
    fingers = tuple(
        dataclasses.replace(f, force=(f.force[0] / 3, f.force[1])) for f in plan.steps[step].fingers
    )
    return _replace_step(plan, step, fingers=fingers)


def finger_off_facet(plan: Plan, step: int = 3, gap: float = 0.01) -> Plan:
    """Rule 3: finger 0 of ``block_carried`` floats ``gap`` metres left of the left facet."""
    f0, *rest = plan.steps[step].fingers
    moved = dataclasses.replace(f0, position=(f0.position[0] - gap, f0.position[1]))
    return _replace_step(plan, step, fingers=(moved, *rest))


def sticking_drift(plan: Plan, from_step: int = 4, slide: float = 1e-3) -> Plan:
    """Rule 3: finger 0 slides ``slide`` metres up its facet from ``from_step`` on."""
    for i in range(from_step, len(plan.steps)):
        f0, *rest = plan.steps[i].fingers
        moved = dataclasses.replace(f0, position=(f0.position[0], f0.position[1] + slide))
        plan = _replace_step(plan, i, fingers=(moved, *rest))
    return plan


def sunk(plan: Plan, depth: float = 0.005) -> Plan:
    """Rule 2: every pose, start and goal shifted down by ``depth`` metres (into the floor)."""
    def down(p: tuple[float, float, float]) -> tuple[float, float, float]:
        return (p[0], p[1] - depth, p[2])
    steps = tuple(dataclasses.replace(s, pose=down(s.pose)) for s in plan.steps)
    return dataclasses.replace(plan, steps=steps, start=down(plan.start), goal=down(plan.goal))


def force_removed(plan: Plan, step: int = 2) -> Plan:
    """Rule 5: the first environment force at ``step`` is dropped, so the weight is unbalanced."""
    return _replace_step(plan, step, environment_forces=plan.steps[step].environment_forces[1:])


def wrong_goal(plan: Plan, offset: float = 0.1) -> Plan:
    """Rule 1: the declared goal is ``offset`` metres right of where the steps end."""
    gx, gy, gt = plan.goal
    return dataclasses.replace(plan, goal=(gx + offset, gy, gt))


def ground_not_opposing(plan: Plan, step: int = 3, angle: float = 0.1) -> Plan:
    """Rule 4: the two left-vertex ground forces turn by +-``angle`` rad off the motion.

    Their sideways parts cancel and they act at the same x, so rule 5 still nearly holds.
    """
    ground = list(plan.steps[step].ground_forces)
    for j, sign in ((0, 1.0), (3, -1.0)):
        fx, fy = ground[j].force
        c, s = math.cos(sign * angle), math.sin(sign * angle)
        ground[j] = dataclasses.replace(ground[j], force=(c * fx - s * fy, s * fx + c * fy))
    return _replace_step(plan, step, ground_forces=tuple(ground))


ALL_PLANS = {
    "resting": block_resting_on_floor,
    "carried": block_carried,
    "pushed": block_pushed_traversal,
}
