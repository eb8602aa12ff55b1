"""Object-versus-environment collision tests on shapely 2 polygons.

The free space is the interior of the environment's boundary minus its obstacles;
an object at a pose is free when it lies inside that set up to a small tolerance
(an object resting on the floor *touches* the environment and is free).
Lengths are metres, angles radians, poses ``(x, y, theta)`` in the world frame.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TypeAlias

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.base import BaseGeometry

from vimiqp.errors import GeometryError
from vimiqp.geometry.polygons import to_world
from vimiqp.scenario import Environment, ObjectShape, Pose

__all__ = ["free_space", "object_polygon", "penetration_depth", "pose_is_free"]

FreeSpace: TypeAlias = Polygon | MultiPolygon


def free_space(environment: Environment) -> FreeSpace:
    """The free space: boundary interior minus the obstacles, as a prepared shapely geometry.

    A ``Polygon`` (possibly with holes); a ``MultiPolygon`` only when obstacles cut the
    boundary's interior into several pieces. Raises ``GeometryError`` if the boundary or
    an obstacle is not a simple polygon, or if nothing is left.
    """
    free = _simple_polygon(environment.boundary, "boundary")
    if environment.obstacles:
        solid = shapely.union_all([_simple_polygon(o, "obstacle") for o in environment.obstacles])
        free = free.difference(solid)
    if free.is_empty or not isinstance(free, Polygon | MultiPolygon):
        raise GeometryError("the obstacles leave no free space inside the boundary")
    shapely.prepare(free)
    return free


def object_polygon(shape: ObjectShape, pose: Pose | Sequence[float]) -> Polygon:
    """The object's outline in the world frame: each vertex is (x, y) + R(theta) b."""
    q = pose.as_tuple() if isinstance(pose, Pose) else tuple(pose)
    return Polygon(to_world(np.asarray(shape.vertices, dtype=float), q))


def penetration_depth(free: BaseGeometry, body: Polygon) -> float:
    """How deep (m) ``body`` reaches out of the free space; 0 if it lies inside it.

    Definition: the overlap O = ``body.difference(free)`` is the part of the body inside
    walls, obstacles or beyond the boundary. The depth is the largest distance to the free
    space over (a) the vertices of O and (b) the centre of O's largest inscribed circle
    (that circle's radius, a lower bound for O's interior points).

    Limits: this is the *deepest point* measure, not the minimum translation that would
    free the body, and it can under-estimate the deepest point when that point is inside O
    but neither a vertex nor the inscribed circle's centre (O's inscribed radius is then
    still a lower bound). It is exact for the usual case of a body corner or edge pushed
    into a wall, and for a body that swallows an obstacle whole. It is 0 exactly when O is
    empty and tiny (~1e-16 m) for bodies that touch the environment up to rounding.
    An empty free space gives ``inf``.
    """
    if free.is_empty:
        return math.inf
    if not shapely.is_prepared(free):
        shapely.prepare(free)
    if free.covers(body):
        return 0.0
    overlap = body.difference(free)
    if overlap.is_empty:
        return 0.0
    corners = shapely.points(shapely.get_coordinates(overlap))
    depth = float(np.max(shapely.distance(free, corners), initial=0.0))
    for part in getattr(overlap, "geoms", [overlap]):
        # The inscribed radius is at most sqrt(area / pi): skip parts that cannot win.
        if isinstance(part, Polygon) and math.sqrt(part.area / math.pi) > depth:
            depth = max(depth, shapely.maximum_inscribed_circle(part).length)
    return depth


def pose_is_free(
    free: BaseGeometry,
    shape: ObjectShape,
    pose: Pose | Sequence[float],
    tolerance: float = 1e-6,
) -> bool:
    """True if the object at ``pose`` penetrates the environment by at most ``tolerance`` m."""
    return penetration_depth(free, object_polygon(shape, pose)) <= tolerance


def _simple_polygon(vertices: Sequence[tuple[float, float]], what: str) -> Polygon:
    polygon = Polygon(vertices)
    if not polygon.is_valid or polygon.area <= 0.0:
        reason = shapely.is_valid_reason(polygon)
        raise GeometryError(f"the {what} is not a simple polygon ({reason})")
    return polygon
