"""The motion level (paper Sec. IV-B): sampled object motions between roadmap regions.

A motion goes from the current pose through a sampled intermediate pose to a target
pose in the overlap of the two regions (or to the goal). The first try is a straight
line; later tries draw the intermediate pose inside the current region (p1), on one
of its edges (p2) or at one of its vertices. Knots are ``dt`` apart, each leg eased in
and out so the object starts and ends at rest (the paper's low-speed assumption), and
bounded per step in translation and rotation. A motion is kept only if the object is
collision-free at every knot and along the way between knots, intermediate
orientations included (the authors' code checks neither).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import shapely
from shapely.geometry import Point, Polygon
from shapely.geometry.base import BaseGeometry
from shapely.ops import nearest_points

from vimiqp.geometry.collision import object_polygon, penetration_depth
from vimiqp.geometry.polygons import to_world
from vimiqp.options import PlannerOptions
from vimiqp.scenario import ObjectShape

Pose3 = tuple[float, float, float]
SampleKind = Literal["straight", "inside", "edge", "vertex", "pivot"]
# How far the object may sink into the environment along a sampled motion (m): well
# inside the 1e-3 m that plan-format rule 2 allows, so a plan passes `verify`.
MOTION_TOLERANCE = 5e-4
CHECK_STEP = 2e-3  # no object point moves more than this (m) between collision checks
LANDING_PRECISION = 1e-7  # m: how close a lowered object comes to what it lands on


@dataclass(frozen=True)
class Motion:
    """New knots (K x 3, world frame, metres and radians), excluding the starting pose.
    ``rest_at``: how many of them come before the rest of an odd try (the planner's
    regrasp, ``proposals.with_rest``): 0 rests at the starting pose; a motion from the air
    that first sets the object on a support rests there, where the environment carries it
    while the fingers move."""

    poses: np.ndarray
    via: Pose3
    target: Pose3
    kind: SampleKind
    rest_at: int = 0


def sample_target(overlap: BaseGeometry, current: Pose3, theta: float, attempt: int,
                  rng: np.random.Generator) -> Pose3:
    """The end pose of a motion into the next region: on the first try the point of the
    regions' overlap closest to the current position, later a uniform random point."""
    if attempt == 0:
        return nearest_target(overlap, current, theta)
    if overlap.area < 1e-12:
        p = overlap.interpolate(rng.uniform(0, overlap.length))
        return (p.x, p.y, theta)
    return (*_uniform_in(overlap, rng), theta)


def nearest_target(overlap: BaseGeometry, current: Pose3, theta: float) -> Pose3:
    """The point of the regions' overlap closest to the current position, at ``theta``:
    the target of the straight line (the first try)."""
    p = nearest_points(overlap, Point(current[0], current[1]))[0]
    return (p.x, p.y, theta)


def sample_via(region: Polygon, current: Pose3, target: Pose3, attempt: int,
               rng: np.random.Generator, options: PlannerOptions) -> tuple[Pose3, SampleKind]:
    """The intermediate pose (Sec. IV-B): the midpoint first, then inside the region
    with probability p1, on an edge with p2, at a vertex otherwise."""
    if attempt == 0:
        mid = tuple((np.asarray(current) + np.asarray(target)) / 2)
        return (float(mid[0]), float(mid[1]), float(mid[2])), "straight"
    theta = current[2]
    u = rng.uniform()
    coords = np.asarray(region.exterior.coords)[:-1]
    if u < options.p_inside:
        x, y = _uniform_in(region, rng)
        return (x, y, theta), "inside"
    if u < options.p_inside + options.p_edge:
        k = int(rng.integers(len(coords)))
        a, b = coords[k], coords[(k + 1) % len(coords)]
        x, y = a + rng.uniform() * (b - a)
        return (float(x), float(y), theta), "edge"
    x, y = coords[int(rng.integers(len(coords)))]
    return (float(x), float(y), theta), "vertex"


def _uniform_in(geometry: BaseGeometry, rng: np.random.Generator) -> tuple[float, float]:
    """A uniform random point of a polygon (rejection from its bounding box)."""
    minx, miny, maxx, maxy = geometry.bounds
    for _ in range(200):
        x, y = rng.uniform(minx, maxx), rng.uniform(miny, maxy)
        if geometry.covers(Point(x, y)):
            return float(x), float(y)
    c = geometry.representative_point()
    return c.x, c.y


def knots(waypoints: list[Pose3], options: PlannerOptions) -> np.ndarray:
    """Knots along the legs between waypoints (excluding the first waypoint), each leg
    eased (smoothstep) so it starts and ends at rest; the per-step move respects the
    translation and rotation bounds."""
    out = []
    for a, b in zip(waypoints, waypoints[1:], strict=False):
        a_, b_ = np.asarray(a), np.asarray(b)
        dist = float(np.hypot(*(b_[:2] - a_[:2])))
        turn = abs(float(b_[2] - a_[2]))
        if dist < 1e-9 and turn < 1e-9:
            continue
        # smoothstep moves at most 1.5x the mean step in its fastest step; a retimed
        # motion (``time_scale``) takes that many times more knots
        n = max(1, math.ceil(options.time_scale * 1.5 * max(
            dist / options.max_step_translation, turn / options.max_step_rotation)))
        for k in range(1, n + 1):
            u = k / n
            s = 3 * u * u - 2 * u**3
            out.append(a_ + s * (b_ - a_))
    return np.array(out).reshape(-1, 3)


def first_collision(free: BaseGeometry, shape: ObjectShape, start: Pose3, poses: np.ndarray
                    ) -> int | None:
    """Index of the first knot whose arrival (from the previous knot) penetrates the
    environment deeper than MOTION_TOLERANCE, checking interpolated poses; None if free."""
    previous = np.asarray(start, dtype=float)
    radius = shape.radius + math.hypot(*shape.com)
    for i, pose in enumerate(poses):
        move = max(float(np.hypot(*(pose[:2] - previous[:2]))),
                   abs(float(pose[2] - previous[2])) * radius)
        n = max(1, math.ceil(move / CHECK_STEP))
        for k in range(1, n + 1):
            q = previous + (k / n) * (pose - previous)
            if penetration_depth(free, object_polygon(shape, q)) > MOTION_TOLERANCE:
                return i
        previous = pose
    return None


def build_motion(free: BaseGeometry, shape: ObjectShape, current: Pose3, via: Pose3,
                 target: Pose3, kind: SampleKind, options: PlannerOptions) -> Motion | None:
    """The knots current -> via -> target, or None if the object would collide."""
    waypoints = [current, via, target] if kind != "straight" else [current, target]
    poses = knots(waypoints, options)
    if len(poses) == 0:
        return None
    if first_collision(free, shape, current, poses) is not None:
        return None
    return Motion(poses, via, target, kind)


def lowered(free: BaseGeometry, shape: ObjectShape, pose: Pose3) -> Pose3 | None:
    """``pose`` moved straight down (-y, gravity in the sagittal plane) until the object
    touches what is below it (to within ``LANDING_PRECISION``); None when nothing is
    below (the object would fall out of the world). A pose that already rests comes back
    (almost) unchanged. The fall is walked in ``CHECK_STEP`` steps, so the object cannot
    pass through a thin ledge, then bisected; ``settled`` then closes the last gap."""
    start = penetration_depth(free, object_polygon(shape, pose))

    def clear(drop: float) -> bool:
        return not _sinks(free, shape, pose, drop, start)

    depth = pose[1] - float(free.bounds[1]) + shape.radius + math.hypot(*shape.com)
    low, high = 0.0, None
    for k in range(1, math.ceil(depth / CHECK_STEP) + 1):
        if not clear(k * CHECK_STEP):
            high = k * CHECK_STEP
            break
        low = k * CHECK_STEP
    if high is None:
        return None
    while high - low > LANDING_PRECISION:
        mid = (low + high) / 2
        low, high = (mid, high) if clear(mid) else (low, mid)
    return (pose[0], pose[1] - low, pose[2])


def supported(free: BaseGeometry, shape: ObjectShape, pose: Pose3, tolerance: float) -> bool:
    """Whether the object rests on something below it: lowering it by ``tolerance`` (m)
    would sink it into the environment. A pose touching only a wall beside or above it
    is not supported: there the fingers carry its whole weight."""
    return _sinks(free, shape, pose, tolerance,
                  penetration_depth(free, object_polygon(shape, pose)))


def _sinks(free: BaseGeometry, shape: ObjectShape, pose: Pose3, drop: float, start: float
           ) -> bool:
    """Whether ``pose`` lowered by ``drop`` (m) reaches deeper into the environment than
    ``start`` (its depth where it is; a settled pose may already sink a little)."""
    below = (pose[0], pose[1] - drop, pose[2])
    return penetration_depth(free, object_polygon(shape, below)) > start + LANDING_PRECISION


def contact_vertices(free: BaseGeometry, shape: ObjectShape, pose: Pose3,
                     tolerance: float) -> list[np.ndarray]:
    """World positions of the object's vertices that touch the environment at ``pose``."""
    body = np.asarray(object_polygon(shape, pose).exterior.coords)[:-1]
    dist = shapely.distance(free.boundary, shapely.points(body))
    return [body[k] for k in np.flatnonzero(dist <= tolerance)]


def pivot_motion(free: BaseGeometry, shape: ObjectShape, current: Pose3, pivot: np.ndarray,
                 theta: float, options: PlannerOptions) -> Motion | None:
    """Turn the object about a touching vertex to orientation ``theta`` (the corner stays
    put: the pivoting the paper's block task shows); None if it would collide."""
    x0 = np.asarray(current[:2], dtype=float)
    turn = theta - current[2]
    if abs(turn) < 1e-9:
        return None
    arm = float(np.hypot(*(x0 - pivot)))
    # Between knots the pose moves on a chord of the arc: keep its dip under the tolerance.
    reach = arm + shape.radius + float(np.hypot(*shape.com))
    chord_step = 2 * math.acos(max(1 - MOTION_TOLERANCE / (2 * reach), -1.0))
    n = max(1, math.ceil(options.time_scale * 1.5 * max(
        abs(turn) / min(options.max_step_rotation, chord_step),
        abs(turn) * arm / options.max_step_translation)))
    poses = []
    for k in range(1, n + 1):
        u = k / n
        phi = (3 * u * u - 2 * u**3) * turn
        c, s = math.cos(phi), math.sin(phi)
        x = pivot + np.array([[c, -s], [s, c]]) @ (x0 - pivot)
        poses.append((float(x[0]), float(x[1]), current[2] + phi))
    knots_ = np.array(poses)
    if first_collision(free, shape, current, knots_) is not None:
        return None
    end = tuple(float(v) for v in knots_[-1])
    return Motion(knots_, end, end, "pivot")  # type: ignore[arg-type]


def vertex_supports(free: BaseGeometry, shape: ObjectShape, current: Pose3,
                    within: BaseGeometry, gravity: bool) -> list[tuple[Pose3, np.ndarray]]:
    """Poses at the current orientation where an object vertex rests on a corner of the
    environment, with that corner: the pivots of the paper's unpeg tasks ("pivoting it
    with respect to one of the vertices of the hole", Sec. V). Only collision-free poses
    whose position lies in ``within`` (the current region) are kept. Nearest first; under
    ``gravity`` (sagittal plane), poses where the object can rest on its own come first,
    since there the fingers are free to regrasp before the turn."""
    theta = current[2]
    offsets = to_world(np.asarray(shape.vertices, dtype=float), (0.0, 0.0, theta))
    supports = []
    for corner in _environment_corners(free):
        for offset in offsets:
            x, y = corner - offset
            if not within.covers(Point(x, y)):
                continue
            pose = (float(x), float(y), theta)
            if penetration_depth(free, object_polygon(shape, pose)) <= MOTION_TOLERANCE:
                unstable = gravity and not rests(free, shape, pose)
                supports.append((unstable, math.hypot(x - current[0], y - current[1]),
                                 pose, corner))
    supports.sort(key=lambda item: item[:2])
    return [(pose, corner) for _, _, pose, corner in supports]


def rests(free: BaseGeometry, shape: ObjectShape, pose: Pose3) -> bool:
    """Whether the centre of mass lies above the span of the touching vertices (gravity
    along -y), so the object could stand there without fingers."""
    touching = contact_vertices(free, shape, pose, 2 * MOTION_TOLERANCE)
    if len(touching) < 2:
        return False
    xs = [float(p[0]) for p in touching]
    com_x = float(to_world(np.asarray([shape.com], dtype=float), pose)[0][0])
    return min(xs) <= com_x <= max(xs)


def _environment_corners(free: BaseGeometry) -> list[np.ndarray]:
    """The vertices of the free space's boundary (walls and obstacles), world frame."""
    rings = [g.exterior for g in getattr(free, "geoms", [free])]
    rings += [r for g in getattr(free, "geoms", [free]) for r in g.interiors]
    return [np.asarray(p, dtype=float) for ring in rings for p in np.asarray(ring.coords)[:-1]]
