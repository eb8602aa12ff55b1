"""The world's surfaces, and sampled poses moved onto the surfaces they nearly touch.

A force acts only where bodies touch (the standard: within 1e-4 m). A sampled knot
whose object comes within ``contact_snap`` (2 mm) of a wall but does not touch it, or
sinks into it by less than that, is *settled*: moved by the smallest change of pose that
closes those contacts exactly, so that the wall can carry the object there and a wall the
object does not touch never pushes it (docs/design.md, "Contacts that touch"). The change
of pose may turn the object a little (measured as the arc its radius of gyration
travels): a peg tilted in its hole then rests on both walls, as it physically can; a
translation alone left the peg task unsolved.

Two kinds of contact, as in the paper's CT3: an object vertex on a world edge, and a
protruding world corner on an object facet. Their gaps are signed distances (m, positive
on the free side), linear in the position and smooth in the angle, so Newton's method on
the chosen set converges in a few steps. Contacts are added greedily, nearest first, and a
contact is kept only if the whole set still closes exactly without sinking the object
deeper anywhere else: in a slot 1 mm wider than the object one wall is closed, not both.

Frames: poses are (x, y, theta) of the body origin in the world frame (m, rad); body
points b are at (x, y) + R(theta) b.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vimiqp.geometry.polygons import rotation, signed_area
from vimiqp.scenario import Environment, ObjectShape

CLOSED = 1e-10  # m: a gap this small is closed (well inside the 1e-4 m of the standard)
NEWTON_STEPS = 8  # quadratic convergence: 3-4 steps reach CLOSED from a 2 mm gap
DEEPER = 1e-9  # m: a settled pose may not sink any contact deeper than before by more


@dataclass(frozen=True)
class Surfaces:
    """Every edge of the world (a, b and the unit normal into the free space, E x 2
    each) and its protruding corners (K x 2): corners of solid material that poke into
    the free space. World frame, metres."""

    edge_a: np.ndarray
    edge_b: np.ndarray
    edge_normal: np.ndarray
    corners: np.ndarray


def _loops(environment: Environment) -> list[tuple[np.ndarray, float]]:
    """Every polygon of the world, counter-clockwise, with +1 where free space is inside
    (the boundary) and -1 where it is outside (obstacles)."""
    loops = [(environment.boundary, 1.0)] + [(obs, -1.0) for obs in environment.obstacles]
    out = []
    for loop, side in loops:
        pts = np.asarray(loop, dtype=float)
        out.append((pts[::-1] if signed_area(loop) < 0 else pts, side))
    return out


def world_surfaces(environment: Environment) -> Surfaces:
    """The edges and protruding corners of ``environment``."""
    a_list, b_list, n_list, corners = [], [], [], []
    for pts, side in _loops(environment):
        n = len(pts)
        for i in range(n):
            a, b = pts[i], pts[(i + 1) % n]
            d = (b - a) / np.linalg.norm(b - a)
            a_list.append(a)
            b_list.append(b)
            n_list.append(side * np.array([-d[1], d[0]]))
            prev = pts[i - 1]
            turn = (a - prev)[0] * (b - a)[1] - (a - prev)[1] * (b - a)[0]
            # A right turn of the CCW free-space boundary is a corner of solid material.
            if side * turn < -1e-12:
                corners.append(a)
    return Surfaces(np.array(a_list), np.array(b_list), np.array(n_list),
                    np.array(corners).reshape(-1, 2))


@dataclass(frozen=True)
class _Pair:
    """One possible contact: object vertex ``index`` on world edge ``other`` (kind "v"),
    or world corner ``other`` on object facet ``index`` (kind "c")."""

    kind: str
    index: int
    other: int


def segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """Distance (m) from p to segment ab and the parameter (0..1) of the closest point."""
    ab = b - a
    s = float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + s * ab))), s


def near_pairs(body: np.ndarray, pose: np.ndarray, surfaces: Surfaces, within: float
               ) -> list[_Pair]:
    """The contacts of the object (body vertices, N x 2, counter-clockwise) at ``pose``
    whose points lie within ``within`` (m) of each other: a vertex near an edge, with the
    object on the edge's free side; a corner near the inside of a facet."""
    world = body @ rotation(pose[2]).T + pose[:2]
    pairs = []
    for v, point in enumerate(world):
        for e in range(len(surfaces.edge_a)):
            a, b, n = surfaces.edge_a[e], surfaces.edge_b[e], surfaces.edge_normal[e]
            dist, _ = segment_distance(point, a, b)
            if dist <= within and np.min((world - point) @ n) >= -within:
                pairs.append(_Pair("v", v, e))
    for k in range(len(body)):
        a, b = world[k], world[(k + 1) % len(body)]
        for j, corner in enumerate(surfaces.corners):
            dist, s = segment_distance(corner, a, b)
            if dist <= within and 0.0 < s < 1.0:
                pairs.append(_Pair("c", k, j))
    return pairs


def _gaps(body: np.ndarray, pose: np.ndarray, surfaces: Surfaces, pairs: list[_Pair]
          ) -> tuple[np.ndarray, np.ndarray]:
    """Signed gaps (m, positive on the free side) and their Jacobian (P x 3) in (x, y,
    theta)."""
    rot = rotation(pose[2])
    gaps, rows = [], []
    for pair in pairs:
        if pair.kind == "v":
            arm = rot @ body[pair.index]
            n = surfaces.edge_normal[pair.other]
            gaps.append(float(n @ (pose[:2] + arm - surfaces.edge_a[pair.other])))
            rows.append([n[0], n[1], n @ np.array([-arm[1], arm[0]])])
        else:
            a = rot @ body[pair.index]
            d = rot @ (body[(pair.index + 1) % len(body)] - body[pair.index])
            inward = np.array([-d[1], d[0]]) / np.linalg.norm(d)
            rel = surfaces.corners[pair.other] - pose[:2]
            gaps.append(float(-inward @ (rel - a)))
            # d/dtheta of -inward . (c - p - a): inward and a both turn with the body
            rows.append([inward[0], inward[1],
                         float(np.array([-inward[1], inward[0]]) @ -(rel - a)
                               + inward @ np.array([-a[1], a[0]]))])
    return np.array(gaps), np.array(rows).reshape(-1, 3)


def _close(body: np.ndarray, pose: np.ndarray, surfaces: Surfaces, pairs: list[_Pair],
           rho: float) -> np.ndarray | None:
    """The nearest pose (theta weighted by ``rho`` m/rad) at which every pair's gap is
    zero, by Gauss-Newton with minimum-norm steps; None if they do not all close."""
    q = pose.copy()
    scale = np.array([1.0, 1.0, 1.0 / rho])
    for _ in range(NEWTON_STEPS):
        g, jac = _gaps(body, q, surfaces, pairs)
        if np.max(np.abs(g)) <= CLOSED:
            return q
        step, *_ = np.linalg.lstsq(jac * scale, -g, rcond=None)
        q = q + step * scale
    g, _ = _gaps(body, q, surfaces, pairs)
    return q if np.max(np.abs(g)) <= CLOSED else None


def settle_pose(shape: ObjectShape, pose: np.ndarray, surfaces: Surfaces, snap: float
                ) -> np.ndarray:
    """``pose`` moved onto the surfaces it comes within ``snap`` (m) of: nearest contacts
    first, each kept only if the set still closes exactly, the pose moves less than
    2 ``snap`` and no contact within 2 ``snap`` sinks deeper than it was."""
    pose = np.asarray(pose, dtype=float)
    if snap <= 0:
        return pose
    body = np.asarray(shape.vertices, dtype=float)
    watched = near_pairs(body, pose, surfaces, 2 * snap)
    if not watched:
        return pose
    before, _ = _gaps(body, pose, surfaces, watched)
    order = np.argsort(np.abs(before), kind="stable")
    rho = max(shape.radius_of_gyration, 1e-6)
    chosen: list[_Pair] = []
    best = pose
    for i in order:
        if abs(before[i]) > snap:
            break
        if watched[i] in chosen:
            continue
        trial = _close_with_followers(body, pose, surfaces, watched, before, snap,
                                      [*chosen, watched[i]], rho)
        if trial is not None:
            best, chosen = trial
    return best


def _close_with_followers(body: np.ndarray, pose: np.ndarray, surfaces: Surfaces,
                          watched: list[_Pair], before: np.ndarray, snap: float,
                          pairs: list[_Pair], rho: float
                          ) -> tuple[np.ndarray, list[_Pair]] | None:
    """Close ``pairs``; where that sinks another watched contact deeper than it was, close
    it too (a sunken block lifted by one corner would tip onto the other), as long as it is
    within ``snap``. The pose and the closed set, or None if they cannot all close within
    a move of 2 ``snap``."""
    for _ in range(len(watched)):
        trial = _close(body, pose, surfaces, pairs, rho)
        if trial is None or _moved(trial, pose, rho) > 2 * snap:
            return None
        after, _ = _gaps(body, trial, surfaces, watched)
        sunk = [k for k in np.flatnonzero(after < np.minimum(before, 0.0) - DEEPER)
                if watched[k] not in pairs]
        if not sunk:
            return trial, pairs
        if any(abs(before[k]) > snap for k in sunk):
            return None
        pairs = pairs + [watched[k] for k in sunk]
    return None


def _moved(a: np.ndarray, b: np.ndarray, rho: float) -> float:
    return float(np.hypot(a[0] - b[0], a[1] - b[1]) + rho * abs(a[2] - b[2]))


def settle_poses(shape: ObjectShape, poses: np.ndarray, surfaces: Surfaces, snap: float,
                 keep_last: bool = False) -> np.ndarray:
    """Every knot of ``poses`` (K x 3) settled; the last one kept as it is when
    ``keep_last`` (the goal pose, which the plan must reach exactly)."""
    out = np.array([settle_pose(shape, p, surfaces, snap) for p in poses]).reshape(-1, 3)
    if keep_last and len(poses):
        out[-1] = poses[-1]
    return out
