"""Rule 4 of plan-format.md: the environment's forces and the table's (ground) friction.

Velocities are backward differences with the object at rest before step 0, as in rule 5:
the velocity at step t of the body point now at world ``p`` is (p - where that body point
was at step t-1) / dt.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from shapely.geometry import Point

from vimiqp.constants import GRAVITY
from vimiqp.planfile import ContactForce, Plan, Step
from vimiqp.verify import geometry as geo
from vimiqp.verify.checks import (
    CONE_TOL,
    DISSIPATION_TOL,
    ENV_CONTACT_TOL,
    FORCE_ZERO,
    GROUND_ANGLE_TOL,
    GROUND_POINT_TOL,
    GROUND_SLIDING_RTOL,
    GROUND_SUM_RTOL,
    MOVING_SPEED,
    NORMAL_ANGLE_TOL,
    NORMAL_LENGTH_TOL,
    NORMAL_PROBE,
    Check,
    worst,
)
from vimiqp.verify.geometry import WorldEdges

ENVIRONMENT_THRESHOLDS = {
    "environment contact": ENV_CONTACT_TOL,
    "environment normal length": NORMAL_LENGTH_TOL,
    "environment normal direction": 0.0,
    "environment normal matches geometry": NORMAL_ANGLE_TOL,
    "environment cone": CONE_TOL,
    "environment maximum dissipation": DISSIPATION_TOL,
}


def environment_checks(plan: Plan, free: Any) -> list[Check]:
    """Where each environment force acts, its normal, its cone and its dissipation."""
    found: dict[str, list[tuple[float, str]]] = {key: [] for key in ENVIRONMENT_THRESHOLDS}
    walls = free.boundary
    world = geo.world_edges(free)
    orientation = 1.0 if geo.signed_area(plan.object.vertices) >= 0 else -1.0
    for i, step in enumerate(plan.steps):
        prev = plan.steps[max(i - 1, 0)]
        poly = geo.outline(plan, step.pose)
        vertices = geo.to_world(step.pose, plan.object.vertices)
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
            allowed = geometry_normals(p, vertices, orientation, world)
            if len(allowed):
                found["environment normal matches geometry"].append(
                    (geo.sector_gap(n, allowed), where))
            found["environment cone"].append(
                (geo.cone_violation(contact.force, n, plan.friction_environment), where))
            found["environment maximum dissipation"].append(
                (_dissipation_gap(plan, prev, step, contact, n), where))
    return [worst(key, 4, ENVIRONMENT_THRESHOLDS[key], items) for key, items in found.items()]


def geometry_normals(p: np.ndarray, vertices: np.ndarray, orientation: float,
                     world: WorldEdges) -> np.ndarray:
    """The contact normals (rows; the normal must lie in the sector they span) that the
    geometry allows at ``p``, from the object's world ``vertices`` and the free space's edges.

    An object vertex on a world edge takes that edge's normal into the free space; a world
    corner on an object facet takes the facet's inward normal; a vertex on a corner (or a
    point on a facet lying along an edge) any normal between all of those. "On" is within
    ENV_CONTACT_TOL. No rows: the point is not on both (the contact check reports it).
    """
    tol = ENV_CONTACT_TOL
    following = np.roll(vertices, -1, axis=0)
    facet_normals = orientation * geo.left_normals(vertices, following)
    on_facets = geo.segment_distances(p, vertices, following) <= tol
    on_edges = (geo.segment_distances(p, world.a, world.b) <= tol) if len(world.a) else (
        np.zeros(0, dtype=bool))
    at_vertex = bool((np.linalg.norm(vertices - p, axis=1) <= tol).any())
    at_corner = len(world.corners) > 0 and bool(
        (np.linalg.norm(world.corners - p, axis=1) <= tol).any())
    if at_vertex and not at_corner:
        return np.asarray(world.normals[on_edges])
    if at_corner and not at_vertex:
        return np.asarray(facet_normals[on_facets])
    return np.vstack([world.normals[on_edges], facet_normals[on_facets]])


def _dissipation_gap(plan: Plan, prev: Step, step: Step, contact: ContactForce,
                     n: np.ndarray) -> float:
    """|f_t + sign(slip) mu f_n| (N) where the object's material point at the contact slips
    faster than MOVING_SPEED along the contact; 0 elsewhere (also for a zero force)."""
    tangent = np.array([-n[1], n[0]])
    slip = float(point_velocity(prev, step, contact.point, plan.dt) @ tangent)
    if abs(slip) <= MOVING_SPEED:
        return 0.0
    f = np.asarray(contact.force, dtype=float)
    return abs(float(f @ tangent) + math.copysign(plan.friction_environment, slip) * float(f @ n))


def ground_checks(plan: Plan) -> list[Check]:
    """Traversal plans: table friction at points of the object, its total, its direction."""
    if plan.plane != "traversal":
        extra = [(float(len(s.ground_forces)), f"step {i}") for i, s in enumerate(plan.steps)]
        return [worst("no ground forces outside traversal", 4, 0.0, extra)]
    limit = (plan.friction_ground or 0.0) * plan.object.mass * GRAVITY
    on_object: list[tuple[float, str]] = []
    total: list[tuple[float, str]] = []
    sliding_total: list[tuple[float, str]] = []
    opposing: list[tuple[float, str]] = []
    for i, step in enumerate(plan.steps):
        prev = plan.steps[max(i - 1, 0)]
        poly = geo.outline(plan, step.pose)
        magnitudes = [float(np.linalg.norm(g.force)) for g in step.ground_forces]
        total.append((sum(magnitudes) - limit, f"step {i}"))
        speeds = []
        for j, ground in enumerate(step.ground_forces):
            where = f"step {i}, ground force {j}"
            on_object.append((max(0.0, geo.signed_distance(poly, ground.point)), where))
            velocity = point_velocity(prev, step, ground.point, plan.dt)
            speed = float(np.linalg.norm(velocity))
            speeds.append(speed)
            if speed > MOVING_SPEED and magnitudes[j] > FORCE_ZERO:
                f = np.asarray(ground.force)
                opposing.append((math.atan2(abs(geo.cross(f, -velocity)),
                                            float(np.dot(f, -velocity))), where))
        vertices = geo.to_world(step.pose, plan.object.vertices)
        vertex_speeds = [float(np.linalg.norm(point_velocity(prev, step, v, plan.dt)))
                         for v in vertices]
        if limit > 0 and min(vertex_speeds + speeds) > MOVING_SPEED:
            sliding_total.append((abs(sum(magnitudes) - limit) / limit, f"step {i}"))
    return [worst("ground force on object", 4, GROUND_POINT_TOL, on_object),
            worst("ground force sum", 4, GROUND_SUM_RTOL * limit, total),
            worst("ground force sum while sliding", 4, GROUND_SLIDING_RTOL, sliding_total),
            worst("ground force opposes motion", 4, GROUND_ANGLE_TOL, opposing)]


def point_velocity(prev: Step, step: Step, point: Any, dt: float) -> np.ndarray:
    """Backward-difference velocity (m/s) of the body point now at world ``point``."""
    then = geo.to_world(prev.pose, geo.to_body(step.pose, point))
    return (np.asarray(point, dtype=float) - then) / dt
