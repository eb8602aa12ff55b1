"""Hand-built plans whose physics is exact, and ways to corrupt them.

Every builder returns a :class:`vimiqp.planfile.Plan` that satisfies the rules of
plan-format.md exactly (up to float rounding), computed with plain numpy and no vimiqp
physics code, so the verifier and the renderer can be tested against known truth.

The object is always a 0.2 m square (body frame centred on its centre of mass), mass 0.1 kg,
inertia m (a^2 + b^2) / 12. Facets: 0 bottom, 1 right, 2 top, 3 left (CCW vertices).
Corruptions each break one rule; the exploits of issue 13 (a)-(e) are plans that passed the
verifier before it checked the rule each breaks. ``with_limits`` adds finger limits (rule 6)
that an exact plan meets, ``move_idle_finger`` moves a free finger without touching rules 1-5.
Use: ``from tests.synthetic_plans import block_carried``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

from tests.scenes import SQUARE  # the same square: half side HALF
from vimiqp.finger_limits import FingerLimits, FingerOrder
from vimiqp.planfile import ContactForce, FingerState, Plan, PlanObject, PlanStats, Step

G = 9.81  # m/s^2
MASS = 0.1  # kg
HALF = 0.1  # m, half the side of the square
INERTIA = MASS * (2 * HALF) ** 2 * 2 / 12  # kg m^2, uniform square about its centre
DT = 0.1  # s
MU_ENV = 0.5  # friction.environment of every plan
OFF = (0.0, 0.0)
UP = (0.0, 1.0)  # the floor's normal
Vec = tuple[float, float]
BOX = ((-0.5, 0.0), (0.5, 0.0), (0.5, 1.0), (-0.5, 1.0))  # 1 m box, floor at y = 0
IDLE = (FingerState((-0.3, 0.5), OFF, None), FingerState((0.3, 0.5), OFF, None))


def _square() -> PlanObject:
    return PlanObject(vertices=SQUARE, com=(0.0, 0.0), mass=MASS, inertia=INERTIA)


def _plan(name: str, plane: str, boundary: tuple[tuple[float, float], ...],
          steps: tuple[Step, ...], friction_finger: float = 0.3,
          friction_ground: float | None = None,
          obstacles: tuple[tuple[Vec, ...], ...] = ()) -> Plan:
    gravity = (0.0, -G) if plane == "sagittal" else (0.0, 0.0)
    return Plan(
        scenario=name, status="solved", plane=plane, dt=DT, gravity=gravity,
        object=_square(), boundary=boundary, obstacles=obstacles,
        friction_finger=friction_finger, friction_environment=MU_ENV,
        friction_ground=friction_ground,
        start=steps[0].pose, goal=steps[-1].pose, steps=steps,
        stats=PlanStats(extra={"synthetic": True}), node_path=(),
    )


def block_resting_on_floor(steps: int = 5, x: float = 0.0) -> Plan:
    """The square resting on the floor of a 1 m box at ``x``; two floor forces at its bottom
    corners carry its weight. With x = -0.4 its left corner sits in the box's corner.

    Fingers are away from the object with zero force; the pose never changes.
    """
    pose = (x, HALF, 0.0)
    half_weight = MASS * G / 2
    floor = tuple(ContactForce(point=(x + dx, 0.0), force=(0.0, half_weight), normal=UP)
                  for dx in (-HALF, HALF))
    return _plan("synthetic-resting", "sagittal", BOX, tuple(
        Step(t=i * DT, pose=pose, fingers=IDLE, environment_forces=floor)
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


def _rotate(theta: float, v: Sequence[float]) -> Vec:
    c, s = math.cos(theta), math.sin(theta)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1])


def _floor_support(x: float, pushes: Sequence[tuple[Vec, Vec]]) -> tuple[ContactForce, ...]:
    """The two floor forces at the bottom corners of the square at rest at (x, HALF) that hold
    it against its weight and the finger ``pushes`` ((point, force) pairs): equal friction,
    the normal forces from the torque balance about the centre."""
    fx, fy = sum(f[0] for _, f in pushes), sum(f[1] for _, f in pushes)
    torque = sum((p[0] - x) * f[1] - (p[1] - HALF) * f[0] for p, f in pushes)
    friction = -fx / 2  # each corner's
    load = MASS * G - fy
    # the corners' torque about the centre: HALF (b_right - b_left) + 2 HALF friction
    shift = (-torque - 2 * HALF * friction) / HALF  # b_right - b_left
    return (ContactForce((x - HALF, 0.0), (friction, (load - shift) / 2), UP),
            ContactForce((x + HALF, 0.0), (friction, (load + shift) / 2), UP))


def block_slid_on_floor(steps: int = 6, speed: float = 0.1) -> Plan:
    """A finger on the left facet, at the centre's height, slides the square along the floor.

    At rest at step 0; from step 1 on it moves ``speed`` m/s in +x, and each bottom corner's
    friction is on its cone's edge against the slip, -mu N (maximum dissipation). The
    friction's torque about the centre loads the front corner: N_front - N_back = mu m g.
    The finger supplies mu m g plus m * accel (accel = speed/dt at step 1, 0 afterwards).
    """
    box = ((-0.5, 0.0), (1.0, 0.0), (1.0, 1.0), (-0.5, 1.0))
    out = []
    for i in range(steps):
        x = speed * DT * i
        friction = MU_ENV * MASS * G if i > 0 else 0.0
        accel = speed / DT if i == 1 else 0.0
        loads = ((MASS * G - friction) / 2, (MASS * G + friction) / 2)
        floor = tuple(ContactForce((x + dx, 0.0), (-MU_ENV * n if i > 0 else 0.0, n), UP)
                      for dx, n in zip((-HALF, HALF), loads, strict=True))
        fingers = (FingerState((x - HALF, HALF), (MASS * accel + friction, 0.0), 3),
                   FingerState((-0.4, 0.8), OFF, None))
        out.append(Step(t=i * DT, pose=(x, HALF, 0.0), fingers=fingers,
                        environment_forces=floor))
    return _plan("synthetic-slid", "sagittal", box, tuple(out))


LEAN = math.radians(20.0)  # tilt of block_leaning_on_step
LEDGE_REACH = 0.15  # m, from the lowest corner along the bottom facet to the step's corner


def block_leaning_on_step(steps: int = 4) -> Plan:
    """The square tilted 20 degrees at rest: its lowest corner on the floor at the origin,
    its bottom facet on the top-left corner of a step (an obstacle).

    Two kinds of contact: an object vertex on a world edge (the floor's normal) and a world
    corner on an object facet (the facet's inward normal). The ledge force is along that
    normal (no friction) with the torque balance about the floor corner; the floor's
    friction takes the ledge force's sideways part.
    """
    c, s = math.cos(LEAN), math.sin(LEAN)
    origin = _rotate(LEAN, (HALF, HALF))  # lowest corner (body (-HALF, -HALF)) at (0, 0)
    ledge = (LEDGE_REACH * c, LEDGE_REACH * s)
    push = MASS * G * origin[0] / LEDGE_REACH  # ledge normal force: torques about (0, 0)
    contacts = (ContactForce((0.0, 0.0), (push * s, MASS * G - push * c), UP),
                ContactForce(ledge, (-push * s, push * c), (-s, c)))
    step = ((ledge[0], 0.0), (ledge[0] + 0.2, 0.0), (ledge[0] + 0.2, ledge[1]), ledge)
    box = ((-0.5, 0.0), (0.8, 0.0), (0.8, 1.0), (-0.5, 1.0))
    fingers = (FingerState((-0.3, 0.5), OFF, None), FingerState((0.5, 0.5), OFF, None))
    pose = (origin[0], origin[1], LEAN)
    return _plan("synthetic-leaning", "sagittal", box, tuple(
        Step(t=i * DT, pose=pose, fingers=fingers, environment_forces=contacts)
        for i in range(steps)), obstacles=(step,))


PRESS = 0.2 * MASS * G  # N, the finger force of block_regrasped_on_floor
CORNER = (HALF, 2 * HALF)  # top-right corner of the square resting at x = 0


def block_regrasped_on_floor() -> Plan:
    """The square at rest on the floor; finger 0 presses down on the top facet at the
    top-right corner (steps 0-1), lets go for one step (2), then pushes left on the right
    facet at the same corner (steps 3-4): a change of facet through a free step."""
    release = (CORNER[0] + 0.02, CORNER[1] + 0.02)
    grips = [FingerState(CORNER, (0.0, -PRESS), 2)] * 2 + [FingerState(release, OFF, None)] + [
        FingerState(CORNER, (-PRESS, 0.0), 1)] * 2
    out = []
    for i, grip in enumerate(grips):
        floor = _floor_support(0.0, [(grip.position, grip.force)])
        out.append(Step(t=i * DT, pose=(0.0, HALF, 0.0), fingers=(grip, IDLE[0]),
                        environment_forces=floor))
    return _plan("synthetic-regrasped", "sagittal", BOX, tuple(out))


SPIN_ARM = 0.08  # m, the height of block_spun_on_table's fingers off the centre line


def block_spun_on_table(steps: int = 6, spin: float = 0.5, centre_share: float = 0.2,
                        support_at_centre: bool = True, mu_ground: float = 0.3) -> Plan:
    """Top view: two fingers turn the square in place at ``spin`` rad/s on a table.

    The table carries ``centre_share`` of the weight at the centre, which does not move and
    sticks: its static friction (half its bound, along the body x axis) stays listed as a
    ground force at a point that does not slide. Each corner carries a quarter of the rest
    and slides, with friction mu on it against its velocity. So while every corner slides
    the total friction is (1 - centre_share) mu m g, rightly less than mu m g.
    ``support_at_centre=False`` leaves the centre's support out of the file (the corners
    unchanged): then every listed point slides, and the total is too small.

    The fingers push on the right facet (body (HALF, SPIN_ARM)) and the left facet (body
    (-HALF, -SPIN_ARM)) along the body x axis: their difference balances the centre's
    friction, their sum the torque of the corners' friction plus I alpha.
    """
    table = ((-0.5, -0.5), (1.0, -0.5), (1.0, 0.5), (-0.5, 0.5))
    corner_friction = (1 - centre_share) * mu_ground * MASS * G / 4
    out = []
    for i in range(steps):
        theta = spin * DT * i
        ground: list[ContactForce] = []
        torque = 0.0
        for vertex in SQUARE if i > 0 else ():
            now, then = _rotate(theta, vertex), _rotate(theta - spin * DT, vertex)
            v = (now[0] - then[0], now[1] - then[1])
            scale = -corner_friction / math.hypot(*v)
            f = (scale * v[0], scale * v[1])
            ground.append(ContactForce(now, f))
            torque += now[0] * f[1] - now[1] * f[0]
        held = centre_share * mu_ground * MASS * G / 2 if support_at_centre and i > 0 else 0.0
        if held:
            ground.append(ContactForce((0.0, 0.0), _rotate(theta, (held, 0.0))))
        alpha = spin / DT if i == 1 else 0.0
        both = (INERTIA * alpha - torque) / SPIN_ARM  # the two pushes' sum
        left = (both - held) / 2
        right = left + held
        fingers = (
            FingerState(_rotate(theta, (HALF, SPIN_ARM)), _rotate(theta, (-right, 0.0)), 1),
            FingerState(_rotate(theta, (-HALF, -SPIN_ARM)), _rotate(theta, (left, 0.0)), 3),
        )
        out.append(Step(t=i * DT, pose=(0.0, 0.0, theta), fingers=fingers,
                        ground_forces=tuple(ground)))
    return _plan("synthetic-spun", "traversal", table, tuple(out), friction_ground=mu_ground)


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
    """Rule 3: both fingers of ``block_carried`` slide ``slide`` metres up their facets from
    ``from_step`` on; together, so that their squeezes' torques still cancel (rule 5)."""
    for i in range(from_step, len(plan.steps)):
        moved = tuple(dataclasses.replace(f, position=(f.position[0], f.position[1] + slide))
                      for f in plan.steps[i].fingers)
        plan = _replace_step(plan, i, fingers=moved)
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
    """Rule 4: the two left-vertex ground forces turn by +-``angle`` rad off the motion,
    each lengthened by 1 / cos(angle) so that its part along the motion is unchanged.

    Their sideways parts cancel and they act at the same x, so rule 5 still holds exactly.
    """
    ground = list(plan.steps[step].ground_forces)
    for j, sign in ((0, 1.0), (3, -1.0)):
        fx, fy = ground[j].force
        c, s = math.cos(sign * angle), math.sin(sign * angle)
        k = 1.0 / math.cos(angle)
        ground[j] = dataclasses.replace(
            ground[j], force=(k * (c * fx - s * fy), k * (s * fx + c * fy)))
    return _replace_step(plan, step, ground_forces=tuple(ground))


def floor_points_off_the_corners(plan: Plan, gap: float = 1e-3) -> Plan:
    """Rule 4: the resting block's floor forces act ``gap`` metres outside its corners, on the
    floor but off the object. Symmetric, so both balances still hold."""
    steps = []
    for step in plan.steps:
        moved = tuple(dataclasses.replace(
            c, point=(c.point[0] + math.copysign(gap, c.point[0] - step.pose[0]), c.point[1]))
            for c in step.environment_forces)
        steps.append(dataclasses.replace(step, environment_forces=moved))
    return dataclasses.replace(plan, steps=tuple(steps))


def torque_off(plan: Plan, step: int = 2, residual: float = 0.01) -> Plan:
    """Rule 5: at ``step`` the resting block's floor load moves between its corners so that
    the torque residual is ``residual`` m g R (R = the corner's distance from the centre);
    the forces still sum to the weight."""
    shift = residual * MASS * G * math.hypot(HALF, HALF) / (2 * HALF)
    left, right = plan.steps[step].environment_forces
    moved = (dataclasses.replace(left, force=(left.force[0], left.force[1] + shift)),
             dataclasses.replace(right, force=(right.force[0], right.force[1] - shift)))
    return _replace_step(plan, step, environment_forces=moved)


def weight_off(plan: Plan, step: int = 2, residual: float = 1e-5) -> Plan:
    """Rule 5: at ``step`` the resting block's two floor forces each carry ``residual`` / 2
    of m g more, so the forces exceed the weight by ``residual`` m g; the torque about the
    centre is unchanged (the corners are symmetric) and each force stays in its cone."""
    extra = residual * MASS * G / 2
    left, right = plan.steps[step].environment_forces
    more = tuple(dataclasses.replace(f, force=(f.force[0], f.force[1] + extra))
                 for f in (left, right))
    return _replace_step(plan, step, environment_forces=more)


def ledge_takes_the_step_normal(plan: Plan) -> Plan:
    """Rule 4: ``block_leaning_on_step``'s ledge contact declares the step's top normal
    (0, 1) instead of the facet's: 20 degrees off, yet its force is still inside the cone."""
    steps = tuple(dataclasses.replace(s, environment_forces=(
        s.environment_forces[0], dataclasses.replace(s.environment_forces[1], normal=UP)))
        for s in plan.steps)
    return dataclasses.replace(plan, steps=steps)


def _move_idle_finger(plan: Plan, finger: int, to: Vec, from_step: int) -> Plan:
    for i in range(from_step, len(plan.steps)):
        fingers = list(plan.steps[i].fingers)
        fingers[finger] = FingerState(to, OFF, None)
        plan = _replace_step(plan, i, fingers=tuple(fingers))
    return plan


def idle_finger_through_object(plan: Plan, step: int = 3) -> Plan:
    """Rule 3: the resting block's finger 0 waits left of the block until ``step - 1`` and
    right of it from ``step`` on: both ends clear, the straight move goes through it."""
    plan = _move_idle_finger(plan, 0, (-0.3, HALF), 0)
    return _move_idle_finger(plan, 0, (0.3, HALF), step)


PILLAR = ((0.25, 0.0), (0.28, 0.0), (0.28, 0.6), (0.25, 0.6))  # of idle_finger_through_wall


def idle_finger_through_wall(plan: Plan, step: int = 3) -> Plan:
    """Rule 3: a pillar stands right of the resting block; finger 1 waits right of it and
    moves left of it at ``step``, through it (both ends in the free space)."""
    plan = dataclasses.replace(plan, obstacles=(PILLAR,))
    return _move_idle_finger(plan, 1, (0.2, 0.5), step)


# --- the exploits of issue 13: each passed the verifier before its rule was checked -----

def no_ground_friction(plan: Plan) -> Plan:
    """(a) ``block_pushed_traversal`` without its ground forces: the square slides over the
    table with no friction, the finger pushing only for the acceleration. Fails "ground
    force sum while sliding" (the total is 0, not mu m g)."""
    steps = []
    for step in plan.steps:
        f0, *rest = step.fingers
        push = f0.force[0] + sum(g.force[0] for g in step.ground_forces)
        steps.append(dataclasses.replace(step, ground_forces=(), fingers=(
            dataclasses.replace(f0, force=(push, 0.0)), *rest)))
    return dataclasses.replace(plan, steps=tuple(steps))


def friction_pushes_forward(plan: Plan) -> Plan:
    """(b) ``block_slid_on_floor`` with no finger: the floor's friction pushes the square
    forward (m accel at step 1, inside the cone), then it slides on with zero friction.
    Fails "environment maximum dissipation"."""
    steps = []
    x = [s.pose[0] for s in plan.steps]
    for i, step in enumerate(plan.steps):
        accel = (x[i] - 2 * x[max(i - 1, 0)] + x[max(i - 2, 0)]) / DT**2
        ahead = MASS * accel  # the floor's forward friction
        # forward friction at the floor turns the square back: the back corner is loaded more
        loads = ((MASS * G + ahead) / 2, (MASS * G - ahead) / 2)
        floor = tuple(ContactForce(c.point, (ahead * n / (MASS * G), n), UP)
                      for c, n in zip(step.environment_forces, loads, strict=True))
        idle = (FingerState((-0.3, 0.8), OFF, None), step.fingers[1])
        steps.append(dataclasses.replace(step, fingers=idle, environment_forces=floor))
    return dataclasses.replace(plan, steps=tuple(steps))


def finger_under_block(plan: Plan) -> Plan:
    """(c) ``block_resting_on_floor`` carried by finger 0 on the bottom facet, between the
    block and the floor, instead of by the floor. Fails "finger in free space"."""
    steps = []
    for step in plan.steps:
        under = FingerState((step.pose[0], 0.0), (0.0, MASS * G), 0)
        steps.append(dataclasses.replace(step, environment_forces=(),
                                         fingers=(under, *step.fingers[1:])))
    return dataclasses.replace(plan, steps=tuple(steps))


TILT = math.radians(40.0)  # of tilted_floor_normals


def tilted_floor_normals(steps: int = 4, push: float = 0.8 * MASS * G) -> Plan:
    """(d) The square at rest on the floor resists a finger's push of 0.8 m g (more than
    mu m g = 0.5 m g) because both floor contacts declare a normal tilted 40 degrees against
    the push. The finger at the centre's height; the back corner's force along its declared
    normal, the front corner takes the rest (inside its declared cone). Fails "environment
    normal matches geometry" (the floor's normal is (0, 1))."""
    normal = (-math.sin(TILT), math.cos(TILT))
    # torque about the centre: HALF (b_front - b_back) - HALF push = 0
    back_load = (MASS * G - push) / 2
    back = (-back_load * math.tan(TILT), back_load)
    front = (-push - back[0], MASS * G - back_load)
    floor = (ContactForce((-HALF, 0.0), back, normal), ContactForce((HALF, 0.0), front, normal))
    fingers = (FingerState((-HALF, HALF), (push, 0.0), 3), IDLE[1])
    return _plan("synthetic-tilted-normals", "sagittal", BOX, tuple(
        Step(t=i * DT, pose=(0.0, HALF, 0.0), fingers=fingers, environment_forces=floor)
        for i in range(steps)))


def facet_change_in_contact(plan: Plan) -> Plan:
    """(e) ``block_regrasped_on_floor`` without its free step: finger 0 goes straight from the
    top facet (step 2) to the right facet (step 3) at the corner, pressing all along. Fails
    "finger facet change"."""
    before = plan.steps[1]
    return _replace_step(plan, 2, fingers=before.fingers,
                         environment_forces=before.environment_forces)


# --- rule 6: finger limits that an exact plan meets ------------------------------------------

def with_limits(plan: Plan, margin: float = 0.05, speed_factor: float = 1.5,
                separation_slack: float = 0.01, order_axis: Vec = (1.0, 0.0),
                order_slack: float = 0.05,
                workspaces: tuple[tuple[Vec, ...], ...] | None = None) -> Plan:
    """``plan`` with every finger limit set so that it holds: each finger's workspace the
    box around its positions widened by ``margin`` (m) (or ``workspaces``), max_speed
    ``speed_factor`` times its fastest move (1 m/s if none moves), separation its closest and
    farthest pair widened by ``separation_slack`` (m), and the order along ``order_axis``
    (unit) with ``order_slack`` (m) more than the plan needs. Counter-clockwise boxes."""
    steps = plan.steps
    count = len(steps[0].fingers)
    if workspaces is None:
        boxes = []
        for c in range(count):
            xs, ys = [s.fingers[c].position[0] for s in steps], [s.fingers[c].position[1]
                                                                 for s in steps]
            x0, y0, x1, y1 = min(xs) - margin, min(ys) - margin, max(xs) + margin, max(ys) + margin
            boxes.append(((x0, y0), (x1, y0), (x1, y1), (x0, y1)))
        workspaces = tuple(boxes)
    moves = [math.dist(a.position, b.position) / plan.dt
             for s0, s1 in zip(steps, steps[1:], strict=False)
             for a, b in zip(s0.fingers, s1.fingers, strict=True)]
    fastest = max(moves, default=0.0)
    gaps = [math.dist(s.fingers[c].position, s.fingers[k].position) for s in steps
            for c in range(count) for k in range(c + 1, count)]
    ahead = [order_axis[0] * (s.fingers[c].position[0] - s.fingers[c + 1].position[0])
             + order_axis[1] * (s.fingers[c].position[1] - s.fingers[c + 1].position[1])
             for s in steps for c in range(count - 1)]
    limits = FingerLimits(
        workspaces=workspaces,
        max_speed=speed_factor * fastest if fastest > 0 else 1.0,
        separation=(min(gaps) - separation_slack, max(gaps) + separation_slack),
        order=FingerOrder(axis=order_axis, slack=max(0.0, max(ahead)) + order_slack),
        robot="synthetic")
    return dataclasses.replace(plan, finger_limits=limits)


def regrasped_with_limits() -> Plan:
    """``block_regrasped_on_floor`` with every finger limit: finger 1 waits at (-0.3, 0.2),
    0.4 m left of finger 0 at the top-right corner, and the order axis points left (-1, 0),
    so finger 0 must stay right of finger 1 (slack 0.05 m). Limits: boxes 0.05 m around each
    finger's positions, max_speed 1.5 x 0.2 sqrt(2) m/s (finger 0's release),
    separation [0.39, 0.4205] m + 0.01 (finger 0 at (0.12, 0.22) while released)."""
    plan = _move_idle_finger(block_regrasped_on_floor(), 1, (-0.3, 2 * HALF), 0)
    return with_limits(plan, order_axis=(-1.0, 0.0))


def move_idle_finger(plan: Plan, finger: int, positions: Sequence[Vec]) -> Plan:
    """Finger ``finger`` (free at every step) at ``positions[i]`` at step i: only rule 6 and
    rule 3's clearance and sweeps see it."""
    steps = []
    for step, position in zip(plan.steps, positions, strict=True):
        fingers = list(step.fingers)
        fingers[finger] = FingerState(position, OFF, None)
        steps.append(dataclasses.replace(step, fingers=tuple(fingers)))
    return dataclasses.replace(plan, steps=tuple(steps))


ALL_PLANS = {
    "resting": block_resting_on_floor,
    "carried": block_carried,
    "pushed": block_pushed_traversal,
    "slid": block_slid_on_floor,
    "leaning": block_leaning_on_step,
    "regrasped": block_regrasped_on_floor,
    "spun": block_spun_on_table,
    "in corner": lambda: block_resting_on_floor(x=-0.4),
}
