"""Rule 3 of plan-format.md: the fingers, at each step and between consecutive steps.

A finger in contact is on its facet, on the facet's outer side in the free space, with its
force in the facet's friction cone; it keeps its body-frame point while it stays on the
facet and changes facet only through a step out of contact. A finger out of contact has no
force and is outside the object and inside the free space, at every step and along its
straight move to the next step (the object's pose interpolated linearly meanwhile).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from shapely.geometry import Point, Polygon

from vimiqp.planfile import FingerState, Plan
from vimiqp.verify import geometry as geo
from vimiqp.verify.checks import (
    CONE_TOL,
    FINGER_CLEARANCE_TOL,
    FINGER_FACET_TOL,
    FINGER_PROBE,
    FINGER_SWEEP_POINTS,
    IDLE_FORCE_TOL,
    MAX_SWEEP_CHECKS,
    MAX_SWEEP_SUBSTEPS,
    STICKING_TOL,
    SWEEP_STEP,
    Check,
    worst,
)

FINGER_THRESHOLDS = {
    "finger on facet": FINGER_FACET_TOL,
    "finger cone": CONE_TOL,
    "finger in free space": FINGER_CLEARANCE_TOL,
    "idle finger force": IDLE_FORCE_TOL,
    "idle finger clearance": FINGER_CLEARANCE_TOL,
    "fingers per step": 0.0,
}


def finger_checks(plan: Plan, free: Any) -> list[Check]:
    """Every rule-3 check of the plan."""
    found: dict[str, list[tuple[float, str]]] = {key: [] for key in FINGER_THRESHOLDS}
    count = len(plan.steps[0].fingers) if plan.steps else 0
    for i, step in enumerate(plan.steps):
        found["fingers per step"].append((float(abs(len(step.fingers) - count)), f"step {i}"))
        world = geo.to_world(step.pose, plan.object.vertices)
        poly = Polygon(world)
        for c, finger in enumerate(step.fingers):
            for key, value in _finger_figures(plan, world, poly, free, finger):
                found[key].append((value, f"step {i}, finger {c}"))
    orientation = [(max(0.0, -geo.signed_area(plan.object.vertices)), "object.vertices")]
    outside_object, outside_free = _sweep_figures(plan, free)
    return [worst("object counter-clockwise", 3, 0.0, orientation)] + [
        worst(key, 3, FINGER_THRESHOLDS[key], items) for key, items in found.items()] + [
        _sticking_check(plan), _facet_change_check(plan),
        worst("idle finger sweep outside object", 3, FINGER_CLEARANCE_TOL, outside_object),
        worst("idle finger sweep in free space", 3, FINGER_CLEARANCE_TOL, outside_free)]


def _finger_figures(plan: Plan, world: np.ndarray, poly: Polygon, free: Any,
                    finger: FingerState) -> list[tuple[str, float]]:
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
    inward = geo.inward_normal(a, b)
    # the finger's side of the facet: FINGER_PROBE out of the object from the finger
    probes = np.array([p, p - FINGER_PROBE * inward])
    return [("finger on facet", geo.segment_distance(p, a, b)),
            ("finger cone", geo.cone_violation(finger.force, inward, plan.friction_finger)),
            ("finger in free space", float(geo.outside_distances(free, probes).max()))]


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
    return worst("finger sticking", 3, STICKING_TOL, found)


def _facet_change_check(plan: Plan) -> Check:
    """A finger goes from one facet to another only through a step out of contact."""
    found: list[tuple[float, str]] = []
    for i in range(1, len(plan.steps)):
        prev, cur = plan.steps[i - 1], plan.steps[i]
        for c, (f0, f1) in enumerate(zip(prev.fingers, cur.fingers, strict=False)):
            where = f"steps {i - 1}-{i}, finger {c}"
            if f0.facet is not None and f1.facet is not None and f0.facet != f1.facet:
                found.append((1.0, f"{where} (facet {f0.facet} to {f1.facet})"))
            else:
                found.append((0.0, where))
    return worst("finger facet change", 3, 0.0, found)


def _sweep_figures(plan: Plan, free: Any) -> tuple[list[tuple[float, str]],
                                                    list[tuple[float, str]]]:
    """Worst depth inside the object and outside the free space of each move of a finger
    that is out of contact at either end, sampled at s = k/N, k = 1..N-1 (the ends are the
    steps' own checks). Idle at both ends, the finger moves straight in the world; in
    contact at one end (touching down or letting go), straight in the object's frame, as
    a hand leaves or meets a moving part; in contact at both, it rides on the object and
    is not swept (plan-format rule 3)."""
    body = Polygon(plan.object.vertices)
    moves: list[tuple[str, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
    too_far: list[tuple[float, str]] = []
    for i in range(1, len(plan.steps)):
        prev, cur = plan.steps[i - 1], plan.steps[i]
        pose0, pose1 = np.asarray(prev.pose, dtype=float), np.asarray(cur.pose, dtype=float)
        for c, (f0, f1) in enumerate(zip(prev.fingers, cur.fingers, strict=False)):
            if f0.facet is not None and f1.facet is not None:
                continue
            where = f"between steps {i - 1} and {i}, finger {c}"
            p0, p1 = np.asarray(f0.position, dtype=float), np.asarray(f1.position, dtype=float)
            n = _sweep_count(pose0, pose1, p0, p1)
            if n > MAX_SWEEP_SUBSTEPS:
                too_far.append((math.inf, f"{where}: moves too far to sweep ({n} samples "
                                          f"needed, more than {MAX_SWEEP_SUBSTEPS})"))
                continue
            s = np.arange(1, n)[:, None] / n
            poses = pose0 + s * (pose1 - pose0)
            if f0.facet is None and f1.facet is None:  # straight in the world
                points = p0 + s * (p1 - p0)
            else:  # touching down or letting go: straight in the object's frame
                b0, b1 = geo.to_body(pose0, p0), geo.to_body(pose1, p1)
                points = np.array([geo.to_world(q, b0 + k * (b1 - b0))
                                   for q, k in zip(poses, s[:, 0], strict=True)])
            moves.append((where, points.reshape(-1, 2), poses, p0, p1))
    if sum(len(m[1]) for m in moves) > MAX_SWEEP_CHECKS:
        failed = [(math.inf, f"every step: more than {MAX_SWEEP_CHECKS} finger sweep samples")]
        return failed, list(failed)
    if not moves:
        return too_far, list(too_far)
    points = np.vstack([m[1] for m in moves])
    poses = np.vstack([m[2] for m in moves])
    cos, sin = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    rel = points - poses[:, :2]  # the points in the body frame of the interpolated poses
    local = np.column_stack([cos * rel[:, 0] + sin * rel[:, 1],
                             -sin * rel[:, 0] + cos * rel[:, 1]])
    inside = geo.inside_depths(body, local)
    outside = geo.outside_distances(free, points)
    starts = np.cumsum([0] + [len(m[1]) for m in moves[:-1]])
    worst_inside = np.maximum.reduceat(inside, starts)
    worst_outside = np.maximum.reduceat(outside, starts)
    return (too_far + [(float(v), m[0]) for v, m in zip(worst_inside, moves, strict=True)],
            too_far + [(float(v), m[0]) for v, m in zip(worst_outside, moves, strict=True)])


def _sweep_count(pose0: np.ndarray, pose1: np.ndarray, p0: np.ndarray, p1: np.ndarray) -> int:
    """Samples of one move: at least FINGER_SWEEP_POINTS, and enough that the finger moves
    at most SWEEP_STEP between samples in the world and relative to the object."""
    dp, dpose = p1 - p0, pose1 - pose0
    arm = max(float(np.linalg.norm(p0 - pose0[:2])), float(np.linalg.norm(p1 - pose1[:2])))
    relative = float(np.linalg.norm(dp - dpose[:2])) + abs(float(dpose[2])) * arm
    travel = max(float(np.linalg.norm(dp)), relative)
    return max(FINGER_SWEEP_POINTS, math.ceil(min(travel / SWEEP_STEP, 1e18)))
