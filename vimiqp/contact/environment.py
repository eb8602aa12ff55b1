"""Environment contacts along a sampled trajectory (paper CT3, Sec. VI-B).

Because the object trajectory is given, every environment contact point and its
friction cone are known before the optimisation: object vertices lying on an
environment edge, and protruding environment corners lying on an object facet.
A contact whose point slips along the surface gets only the cone edge that
opposes the slip (maximum dissipation); a sticking one gets the whole cone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import Polygon

from vimiqp.constants import GRAVITY
from vimiqp.contact.kinematics import backward_velocity, body_points_world
from vimiqp.geometry.polygons import rotation
from vimiqp.geometry.surfaces import segment_distance, world_surfaces
from vimiqp.scenario import Scenario


@dataclass(frozen=True)
class EnvContact:
    """One environment contact at one step: world point (m), unit normal into the object,
    and the rays (unit-normal + mu * tangent combinations) spanning the allowed forces."""

    step: int
    point: tuple[float, float]
    normal: tuple[float, float]
    rays: tuple[tuple[float, float], ...]
    sliding: bool


@dataclass(frozen=True)
class GroundContact:
    """Table friction at one support point of the object (traversal plane) at one step.

    ``fixed_force`` is set when the point slides: the force is then known exactly
    (its share mu_g m g w of the load, against the velocity); otherwise the force is
    free with norm at most ``bound`` (N)."""

    step: int
    point: tuple[float, float]
    bound: float
    fixed_force: tuple[float, float] | None


def environment_edges(scenario: Scenario) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """(a, b, normal into free space) of every edge of the boundary and the obstacles."""
    surfaces = world_surfaces(scenario.environment)
    return list(zip(surfaces.edge_a, surfaces.edge_b, surfaces.edge_normal, strict=True))


def protruding_corners(scenario: Scenario) -> list[np.ndarray]:
    """Environment corners that poke into the free space (reflex corners of the free space)."""
    return list(world_surfaces(scenario.environment).corners)


def _cone_rays(normal: np.ndarray, slip: np.ndarray, mu: float, slip_speed: float):
    tangent = np.array([normal[1], -normal[0]])
    v_t = float(np.dot(slip, tangent))
    if abs(v_t) > slip_speed:
        # Max dissipation: friction opposes the slip, at the edge of the cone.
        ray = normal - mu * np.sign(v_t) * tangent
        return (tuple(ray),), True
    return (tuple(normal + mu * tangent), tuple(normal - mu * tangent)), False


# Seen: a scripted knot at exactly 1e-4 m from the floor was a contact here and 1e-4 +
# 2.9e-18 m in verify, which failed the plan (tests/search/test_guided.py).
TOUCH_MARGIN = 1e-6


def detect_contacts(scenario: Scenario, poses: np.ndarray, dt: float, tolerance: float,
                    slip_speed: float) -> tuple[EnvContact, ...]:
    """All environment contacts along the trajectory (poses: T x 3, world frame): the pairs
    closer than ``tolerance`` (m) by a relative margin of TOUCH_MARGIN, so that a pair at
    the tolerance itself, which an independent recomputation (``vimiqp verify``) may find
    a few 1e-18 m beyond it, carries no force."""
    tolerance *= 1.0 - TOUCH_MARGIN
    mu = scenario.friction.environment
    body = np.asarray(scenario.object.vertices, dtype=float)
    world = body_points_world(body, poses)
    vel = np.stack([backward_velocity(world[:, v], dt) for v in range(len(body))], axis=1)
    contacts: list[EnvContact] = []
    surfaces = world_surfaces(scenario.environment)
    edges = list(zip(surfaces.edge_a, surfaces.edge_b, surfaces.edge_normal, strict=True))
    corners = list(surfaces.corners)
    for t in range(len(poses)):
        for v in range(len(body)):
            for a, b, normal in edges:
                dist, _ = segment_distance(world[t, v], a, b)
                # A wall pushes along its normal only if the object lies on its side (a
                # vertex touching a wall's end corner from beyond does not qualify).
                if dist <= tolerance and np.min((world[t] - world[t, v]) @ normal) >= -tolerance:
                    rays, sliding = _cone_rays(normal, vel[t, v], mu, slip_speed)
                    contacts.append(EnvContact(t, tuple(world[t, v]), tuple(normal), rays, sliding))
        contacts += _corner_contacts(t, world[t], poses, corners, tolerance, mu, slip_speed, dt)
    return tuple(contacts)


def _corner_contacts(t: int, verts: np.ndarray, poses: np.ndarray, corners: list[np.ndarray],
                     tolerance: float, mu: float, slip_speed: float, dt: float) -> list[EnvContact]:
    out = []
    n = len(verts)
    for corner in corners:
        if np.min(np.linalg.norm(verts - corner, axis=1)) <= tolerance:
            continue  # a vertex-on-edge contact already covers this point
        for k in range(n):
            a, b = verts[k], verts[(k + 1) % n]
            dist, _ = segment_distance(corner, a, b)
            if dist > tolerance:
                continue
            d = (b - a) / np.linalg.norm(b - a)
            normal = np.array([-d[1], d[0]])  # inward normal of a CCW facet
            slip = _material_velocity(corner, poses, t, dt)
            rays, sliding = _cone_rays(normal, slip, mu, slip_speed)
            out.append(EnvContact(t, tuple(corner), tuple(normal), rays, sliding))
    return out


def _material_velocity(point: np.ndarray, poses: np.ndarray, t: int, dt: float) -> np.ndarray:
    """Velocity of the object's material point that sits at ``point`` at step t."""
    if t == 0:
        return np.zeros(2)
    x, y, th = poses[t]
    body = rotation(th).T @ (point - (x, y))
    xp, yp, thp = poses[t - 1]
    before = np.array([xp, yp]) + rotation(thp) @ body
    return (point - before) / dt


SUPPORT_POINTS = 32  # about this many area support points (``ground_support: area``)


def support_points(vertices: tuple[tuple[float, float], ...], mode: str
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Where the table carries the object (body frame, N x 2, m) and each point's share
    of the load (N, summing to 1).

    ``vertices``: the paper's model (Sec. VI-B), equal loads at the vertices. ``area``:
    a uniform plate, as the object's uniform density implies: its constrained Delaunay
    triangles, each cut into k x k equal triangles (k so that there are about
    SUPPORT_POINTS in all), loaded at their centroids in proportion to their areas. The
    load's centre is then the centre of mass, and a long slab resists turning about its
    middle as a plate does, not as two loaded ends."""
    body = np.asarray(vertices, dtype=float)
    if mode == "vertices":
        return body, np.full(len(body), 1.0 / len(body))
    triangles = [np.asarray(t.exterior.coords)[:3] for t in
                 shapely.constrained_delaunay_triangles(Polygon(body)).geoms]
    k = max(1, math.ceil(math.sqrt(SUPPORT_POINTS / len(triangles))))
    points, areas = [], []
    for a, b, c in triangles:
        for centre, area in _subdivided(a, b, c, k):
            points.append(centre)
            areas.append(area)
    weights = np.asarray(areas) / np.sum(areas)
    return np.asarray(points), weights


def _subdivided(a: np.ndarray, b: np.ndarray, c: np.ndarray, k: int
                ) -> list[tuple[np.ndarray, float]]:
    """Centroids and areas of the k^2 equal triangles of a k x k split of triangle abc."""
    u, v = (b - a) / k, (c - a) / k
    area = abs(u[0] * v[1] - u[1] * v[0]) / 2
    out = []
    for i in range(k):
        for j in range(k - i):
            corner = a + i * u + j * v
            out.append((corner + (u + v) / 3, area))  # the upright triangle
            if i + j < k - 1:
                out.append((corner + 2 * (u + v) / 3, area))  # the inverted one beside it
    return out


def ground_contacts(scenario: Scenario, poses: np.ndarray, dt: float, slip_speed: float,
                    gravity: float = GRAVITY) -> tuple[GroundContact, ...]:
    """Table friction at every support point (traversal plane only; Sec. VI-B, with the
    load spread as ``friction.ground_support`` says: ``support_points``)."""
    if scenario.plane != "traversal":
        return ()
    body, weights = support_points(scenario.object.vertices, scenario.friction.ground_support)
    load = scenario.friction.ground * scenario.object.mass * gravity
    world = body_points_world(body, poses)
    out = []
    for v in range(len(body)):
        bound = load * float(weights[v])
        vel = backward_velocity(world[:, v], dt)
        for t in range(len(poses)):
            speed = float(np.linalg.norm(vel[t]))
            fixed = tuple(-bound * vel[t] / speed) if speed > slip_speed else None
            out.append(GroundContact(t, tuple(world[t, v]), bound, fixed))
    return tuple(out)
