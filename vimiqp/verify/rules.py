"""Independent check of a plan's physics: the rules of plan-format.md, recomputed from the file.

This module deliberately shares no code with the planner (no vimiqp.geometry, no
vimiqp.contact): a bug in the planner's geometry or contact model must not be able to pass
here unseen. It uses numpy, shapely and its own few lines of planar geometry, kept in
vimiqp.verify_geometry.

Conventions: poses are (x, y, theta) of the body origin in the world frame (m, rad); a body
point b is at (x, y) + R(theta) b. Velocities and accelerations are backward differences with
the object at rest before step 0 (pose[-2] = pose[-1] = pose[0]), as in rule 5.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from shapely.geometry import Point, Polygon
from shapely.geometry.base import BaseGeometry

from vimiqp.constants import GRAVITY
from vimiqp.planfile import Plan, Step
from vimiqp.verify import geometry as geo
from vimiqp.verify.geometry import PoseLike as PoseLike  # re-exported, as before the split

if TYPE_CHECKING:  # only the type: no scenario or geometry code runs here
    from vimiqp.scenario import Scenario

log = logging.getLogger(__name__)

G = GRAVITY  # m/s^2, also the normalisation of traversal plans (which have no gravity)

# Thresholds. Lengths in m, angles in rad, forces in N, balances as fractions.
ENDPOINT_TOL = 1e-6  # rule 1: first/last pose vs start/goal, position (m) and angle (rad)
PENETRATION_TOL = 1e-3  # rule 2: depth of the object outside the free space (m)
SWEEP_STEP = 2e-3  # rule 2: no object point moves more than this between two checks (m)
# Rule 2: a pair of steps needing more sub-steps fails (20 m of travel; a planned step moves
# a few cm); so does a plan needing more in all (the check stays well under a minute).
MAX_SWEEP_SUBSTEPS = 10_000
MAX_SWEEP_CHECKS = 200_000
FINGER_FACET_TOL = 1e-4  # rule 3: distance of a contact finger from its facet segment (m)
CONE_TOL = 1e-4  # rules 3, 4: tangential force beyond mu * normal, or pulling force (N)
IDLE_FORCE_TOL = 1e-6  # rule 3: force of a finger with facet null (N)
FINGER_CLEARANCE_TOL = 1e-4  # rule 3: idle finger inside the object or the solid (m)
STICKING_TOL = 1e-4  # rule 3: body-frame drift of a finger kept on one facet, per step (m)
ENV_CONTACT_TOL = 5e-3  # rule 4: environment force point to object and to environment (m)
NORMAL_LENGTH_TOL = 1e-6  # rule 4: | |normal| - 1 |
NORMAL_PROBE = 1e-3  # rule 4: probe distance to tell which way a normal points (m)
GROUND_POINT_TOL = 1e-4  # rule 4: ground force point outside the object (m)
GROUND_SUM_RTOL = 1e-6  # rule 4: relative slack on sum |f| <= mu_ground m g
MOVING_SPEED = 1e-3  # rule 4: a body point faster than this (m/s) is sliding
# Rule 4: angle between a sliding point's ground force and minus its velocity. The paper
# (Sec. V-B) sets that force to -mu v/|v| exactly for the known motion, so only rounding
# separates the two; 1e-3 rad (0.06 degrees) leaves room for that and nothing else.
GROUND_ANGLE_TOL = 1e-3
FORCE_ZERO = 1e-9  # N: a ground force smaller than this has no direction to check
FORCE_BALANCE_TOL = 0.01  # rule 5: |m a - sum f - m g| / (m 9.81)
TORQUE_BALANCE_TOL = 0.05  # rule 5: |I alpha - sum r x f| / (m 9.81 radius)
GRAVITY_TOL = 1e-6  # rule 5: plan gravity vs the plane's (m/s^2)
SCENARIO_TOL = 1e-9  # rule 0: plan copy of the scenario (m, rad, kg)
MASS_PROPERTY_TOL = 1e-6  # rule 0: com (m) and relative inertia vs a uniform polygon


@dataclass(frozen=True)
class Check:
    """One verified property: the worst value found over the plan and where it occurs."""

    name: str
    rule: int  # plan-format rule 1..5 (0: matches the scenario)
    value: float  # worst figure found, SI units (see the thresholds above)
    threshold: float
    passed: bool
    where: str  # e.g. "step 7, finger 1"

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready; infinite values (nothing sensible to measure) become null."""
        value = self.value if math.isfinite(self.value) else None
        return {"name": self.name, "rule": self.rule, "value": value,
                "threshold": self.threshold, "passed": self.passed, "where": self.where}


@dataclass(frozen=True)
class Verification:
    """All checks of one plan; ``passed`` iff every check passed."""

    checks: tuple[Check, ...]
    passed: bool

    @property
    def failures(self) -> tuple[Check, ...]:
        """The checks that failed, in order."""
        return tuple(c for c in self.checks if not c.passed)

    def failed_rules(self) -> str:
        """E.g. ``rule 3 (finger cone at step 3, finger 0); rule 5 (force balance at step 2)``."""
        return "; ".join(f"rule {c.rule} ({c.name} at {c.where})" for c in self.failures)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready, for a plan's ``stats.verification``."""
        return {"passed": self.passed, "checks": [c.as_dict() for c in self.checks]}


def verify_plan(plan: Plan, scenario: Scenario | None = None) -> Verification:
    """Check a plan against rules 1-5 of plan-format.md (and rule 0 if ``scenario`` is given)."""
    checks: list[Check] = []
    if scenario is not None:
        checks += _scenario_checks(plan, scenario)
    if plan.status != "solved":
        found = [(float(len(plan.steps)), f"status {plan.status}, {len(plan.steps)} steps")]
        checks.append(_worst("no steps for unsolved plan", 1, 0.0, found))
    else:
        free = geo.free_space(plan)
        checks += _endpoint_checks(plan)
        checks.append(_penetration_check(plan, free))
        checks += _finger_checks(plan, free)
        checks.append(_sticking_check(plan))
        checks += _environment_checks(plan, free)
        checks += _ground_checks(plan)
        checks += _balance_checks(plan)
    result = Verification(tuple(checks), all(c.passed for c in checks))
    log.debug("verified %s: %d checks, %d failed", plan.scenario, len(checks),
              len(result.failures))
    return result


def _worst(name: str, rule: int, threshold: float, found: Iterable[tuple[float, str]]) -> Check:
    value, where = max(found, key=lambda item: item[0], default=(0.0, "nothing to check"))
    return Check(name, rule, float(value), threshold, bool(value <= threshold), where)


# --- rule 1 ------------------------------------------------------------------------------

def _endpoint_checks(plan: Plan) -> list[Check]:
    if not plan.steps:
        nothing = [(math.inf, "solved plan without steps")]
        return [_worst("endpoint position", 1, ENDPOINT_TOL, nothing),
                _worst("endpoint angle", 1, ENDPOINT_TOL, nothing)]
    last = len(plan.steps) - 1
    pairs = (("start vs step 0", plan.start, plan.steps[0].pose),
             (f"goal vs step {last}", plan.goal, plan.steps[-1].pose))
    position = [(math.hypot(a[0] - b[0], a[1] - b[1]), w) for w, a, b in pairs]
    angle = [(abs(geo.wrap(a[2] - b[2])), w) for w, a, b in pairs]
    return [_worst("endpoint position", 1, ENDPOINT_TOL, position),
            _worst("endpoint angle", 1, ENDPOINT_TOL, angle)]


# --- rule 2 ------------------------------------------------------------------------------

def _penetration_check(plan: Plan, free: BaseGeometry) -> Check:
    found: list[tuple[float, str]] = []
    poses = [np.asarray(s.pose, dtype=float) for s in plan.steps]
    counts = _sweep_counts(plan, poses)
    if sum(counts) > MAX_SWEEP_CHECKS:
        found.append((math.inf, f"every step: {sum(counts)} sweep checks needed, more than "
                                f"{MAX_SWEEP_CHECKS}"))
        counts = [1] * len(counts)  # the plan fails anyway: check the steps alone
    for i, pose in enumerate(poses):
        found.append((geo.depth(geo.outline(plan, pose), free), f"step {i}"))
        if i == 0:
            continue
        n = counts[i - 1]
        if n > MAX_SWEEP_SUBSTEPS:
            found.append((math.inf, f"between steps {i - 1} and {i}: moves too far to sweep "
                                    f"({n} checks needed, more than {MAX_SWEEP_SUBSTEPS})"))
            continue
        delta = pose - poses[i - 1]
        for k in range(1, n):
            between = poses[i - 1] + delta * (k / n)
            found.append((geo.depth(geo.outline(plan, between), free),
                          f"between steps {i - 1} and {i} (s={k / n:.2f})"))
    return _worst("penetration", 2, PENETRATION_TOL, found)


def _sweep_counts(plan: Plan, poses: list[np.ndarray]) -> list[int]:
    """Sub-steps between each pair of poses so that no object point moves more than
    SWEEP_STEP between two checks (the farthest point's travel bounds them)."""
    reach = geo.reach(plan)
    counts = []
    for before, after in zip(poses, poses[1:], strict=False):
        delta = after - before
        travel = math.hypot(delta[0], delta[1]) + abs(delta[2]) * reach
        counts.append(max(1, math.ceil(min(travel / SWEEP_STEP, 1e18))))
    return counts


# --- rule 3 ------------------------------------------------------------------------------

def _finger_checks(plan: Plan, free: BaseGeometry) -> list[Check]:
    found: dict[str, list[tuple[float, str]]] = {
        "finger on facet": [], "finger cone": [], "idle finger force": [],
        "idle finger clearance": [], "fingers per step": [],
    }
    count = len(plan.steps[0].fingers) if plan.steps else 0
    for i, step in enumerate(plan.steps):
        found["fingers per step"].append((float(abs(len(step.fingers) - count)), f"step {i}"))
        world = geo.to_world(step.pose, plan.object.vertices)
        poly = Polygon(world)
        for c, finger in enumerate(step.fingers):
            for key, value in _finger_figures(plan, world, poly, free, finger):
                found[key].append((value, f"step {i}, finger {c}"))
    thresholds = {"finger on facet": FINGER_FACET_TOL, "finger cone": CONE_TOL,
                  "idle finger force": IDLE_FORCE_TOL,
                  "idle finger clearance": FINGER_CLEARANCE_TOL, "fingers per step": 0.0}
    orientation = [(max(0.0, -geo.signed_area(plan.object.vertices)), "object.vertices")]
    return [_worst("object counter-clockwise", 3, 0.0, orientation)] + [
        _worst(key, 3, thresholds[key], items) for key, items in found.items()]


def _finger_figures(plan: Plan, world: np.ndarray, poly: Polygon, free: BaseGeometry,
                    finger: Any) -> list[tuple[str, float]]:
    """(check, figure) pairs of one finger at one step."""
    p = np.asarray(finger.position, dtype=float)
    if finger.facet is None:
        q = Point(p)
        inside_object = poly.exterior.distance(q) if poly.contains(q) else 0.0
        outside_free = 0.0 if free.contains(q) else free.distance(q)
        return [("idle finger force", float(np.linalg.norm(finger.force))),
                ("idle finger clearance", max(inside_object, outside_free))]
    n = len(world)
    if not 0 <= finger.facet < n:
        return [("finger on facet", math.inf)]
    a, b = world[finger.facet], world[(finger.facet + 1) % n]
    return [("finger on facet", geo.segment_distance(p, a, b)),
            ("finger cone", geo.cone_violation(finger.force, geo.inward_normal(a, b),
                                               plan.friction_finger))]


def _sticking_check(plan: Plan) -> Check:
    """Sticking contact: a finger kept on one facet keeps its body-frame point."""
    found: list[tuple[float, str]] = []
    for i in range(1, len(plan.steps)):
        prev, cur = plan.steps[i - 1], plan.steps[i]
        for c, (f0, f1) in enumerate(zip(prev.fingers, cur.fingers, strict=False)):
            if f0.facet is None or f0.facet != f1.facet:
                continue
            drift = geo.to_body(cur.pose, f1.position) - geo.to_body(prev.pose, f0.position)
            found.append((float(np.linalg.norm(drift)), f"steps {i - 1}-{i}, finger {c}"))
    return _worst("finger sticking", 3, STICKING_TOL, found)


# --- rule 4 ------------------------------------------------------------------------------

def _environment_checks(plan: Plan, free: BaseGeometry) -> list[Check]:
    found: dict[str, list[tuple[float, str]]] = {
        "environment contact": [], "environment normal length": [],
        "environment normal direction": [], "environment cone": []}
    walls = free.boundary
    for i, step in enumerate(plan.steps):
        poly = geo.outline(plan, step.pose)
        for j, contact in enumerate(step.environment_forces):
            where = f"step {i}, environment force {j}"
            q = Point(contact.point)
            found["environment contact"].append(
                (max(poly.exterior.distance(q), walls.distance(q)), where))
            length = 0.0 if contact.normal is None else float(np.linalg.norm(contact.normal))
            found["environment normal length"].append((abs(length - 1.0), where))
            if length == 0.0:
                continue
            n = np.asarray(contact.normal, dtype=float) / length
            p = np.asarray(contact.point, dtype=float)
            # slope of the signed distance along n: -1 straight into the object, +1 out of it
            slope = (geo.signed_distance(poly, p + NORMAL_PROBE * n)
                     - geo.signed_distance(poly, p - NORMAL_PROBE * n)) / (2 * NORMAL_PROBE)
            # A vertex resting on a wall takes the wall's normal, which need not enter the
            # object's corner: then it is enough that the object lies on the normal's side.
            side = float(np.min((np.asarray(poly.exterior.coords) - p) @ n))
            found["environment normal direction"].append(
                (0.0 if side >= -ENV_CONTACT_TOL else slope, where))
            found["environment cone"].append(
                (geo.cone_violation(contact.force, n, plan.friction_environment), where))
    thresholds = {"environment contact": ENV_CONTACT_TOL,
                  "environment normal length": NORMAL_LENGTH_TOL,
                  "environment normal direction": 0.0, "environment cone": CONE_TOL}
    return [_worst(key, 4, thresholds[key], items) for key, items in found.items()]


def _ground_checks(plan: Plan) -> list[Check]:
    if plan.plane != "traversal":
        extra = [(float(len(s.ground_forces)), f"step {i}") for i, s in enumerate(plan.steps)]
        return [_worst("no ground forces outside traversal", 4, 0.0, extra)]
    limit = (plan.friction_ground or 0.0) * plan.object.mass * G
    on_object: list[tuple[float, str]] = []
    total: list[tuple[float, str]] = []
    opposing: list[tuple[float, str]] = []
    for i, step in enumerate(plan.steps):
        prev = plan.steps[max(i - 1, 0)]
        poly = geo.outline(plan, step.pose)
        magnitudes = [float(np.linalg.norm(g.force)) for g in step.ground_forces]
        total.append((sum(magnitudes) - limit, f"step {i}"))
        for j, ground in enumerate(step.ground_forces):
            where = f"step {i}, ground force {j}"
            on_object.append((max(0.0, geo.signed_distance(poly, ground.point)), where))
            velocity = _point_velocity(prev, step, ground.point, plan.dt)
            speed = float(np.linalg.norm(velocity))
            if speed > MOVING_SPEED and magnitudes[j] > FORCE_ZERO:
                f = np.asarray(ground.force)
                opposing.append((math.atan2(abs(geo.cross(f, -velocity)),
                                            float(np.dot(f, -velocity))), where))
    return [_worst("ground force on object", 4, GROUND_POINT_TOL, on_object),
            _worst("ground force sum", 4, GROUND_SUM_RTOL * limit, total),
            _worst("ground force opposes motion", 4, GROUND_ANGLE_TOL, opposing)]


def _point_velocity(prev: Step, step: Step, point: Any, dt: float) -> np.ndarray:
    """Backward-difference velocity (m/s) of the body point now at world ``point``."""
    then = geo.to_world(prev.pose, geo.to_body(step.pose, point))
    return (np.asarray(point, dtype=float) - then) / dt


# --- rule 5 ------------------------------------------------------------------------------

def _balance_checks(plan: Plan) -> list[Check]:
    m, inertia, dt = plan.object.mass, plan.object.inertia, plan.dt
    steps = plan.steps
    centre = np.array([geo.to_world(s.pose, plan.object.com) for s in steps]).reshape(-1, 2)
    theta = np.array([s.pose[2] for s in steps])
    # at rest before step 0: pad with two copies of the first state
    c = np.vstack([centre[:1], centre[:1], centre]) if steps else centre
    th = np.concatenate([theta[:1], theta[:1], theta])
    accel = (c[2:] - 2 * c[1:-1] + c[:-2]) / dt**2
    alpha = (th[2:] - 2 * th[1:-1] + th[:-2]) / dt**2
    gravity = np.asarray(plan.gravity)
    torque_scale = m * G * geo.reach(plan, plan.object.com)  # N m
    force: list[tuple[float, str]] = []
    torque: list[tuple[float, str]] = []
    for i, step in enumerate(steps):
        applied = _applied_forces(step)
        total = sum((f for _, f in applied), np.zeros(2))
        moment = sum(geo.cross(p - centre[i], f) for p, f in applied)
        residual = m * accel[i] - total - m * gravity
        force.append((float(np.linalg.norm(residual)) / (m * G), f"step {i}"))
        torque.append((abs(inertia * alpha[i] - moment) / torque_scale, f"step {i}"))
    expected = {"sagittal": (0.0, -G), "traversal": (0.0, 0.0)}.get(plan.plane)
    wrong = math.inf if expected is None else float(np.linalg.norm(gravity - expected))
    return [_worst("gravity of the plane", 5, GRAVITY_TOL, [(wrong, f"plane {plan.plane}")]),
            _worst("force balance", 5, FORCE_BALANCE_TOL, force),
            _worst("torque balance", 5, TORQUE_BALANCE_TOL, torque)]


def _applied_forces(step: Step) -> list[tuple[np.ndarray, np.ndarray]]:
    """(world point, force) of every finger, environment and ground force at one step."""
    pairs = [(f.position, f.force) for f in step.fingers]
    pairs += [(e.point, e.force) for e in (*step.environment_forces, *step.ground_forces)]
    return [(np.asarray(p, dtype=float), np.asarray(f, dtype=float)) for p, f in pairs]


# --- rule 0: the plan copies its scenario ------------------------------------------------

def _scenario_checks(plan: Plan, scenario: Scenario) -> list[Check]:
    env = scenario.environment
    obstacles = [math.inf] if len(plan.obstacles) != len(env.obstacles) else [
        geo.polygon_gap(a, b) for a, b in zip(plan.obstacles, env.obstacles, strict=True)]
    found = [
        (0.0 if plan.plane == scenario.plane else math.inf, "plane"),
        (geo.polygon_gap(plan.boundary, env.boundary), "environment.boundary"),
        (max(obstacles, default=0.0), "environment.obstacles"),
        (geo.polygon_gap(plan.object.vertices, scenario.object.vertices), "object.vertices"),
        (abs(plan.object.mass - scenario.object.mass), "object.mass"),
        (geo.pose_gap(plan.start, scenario.start.as_tuple()), "start"),
        (geo.pose_gap(plan.goal, scenario.goal.as_tuple()), "goal"),
    ]
    com, inertia = geo.uniform_mass_properties(plan.object.vertices, plan.object.mass)
    mass_properties = [
        (float(np.linalg.norm(np.asarray(plan.object.com) - com)), "object.com"),
        (abs(plan.object.inertia - inertia) / inertia, "object.inertia (relative)")]
    return [_worst("matches scenario", 0, SCENARIO_TOL, found),
            _worst("uniform-density mass properties", 0, MASS_PROPERTY_TOL, mass_properties)]
