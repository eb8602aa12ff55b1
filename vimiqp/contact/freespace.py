"""Where a finger out of contact may be (paper CT4): convex pieces as half-plane sets.

Two families, both exact for the given trajectory:

* world pieces: the environment's free space, eroded by the finger radius (a finger
  cannot squeeze between the object and a wall it rests on), cut into convex pieces;
  both ends of a finger's move between two steps lie in one common piece, so the move
  never crosses a wall.
* object pieces, in the body frame: the outer half-plane of every convex-hull facet
  and the convex pieces of the pockets (hull minus object) of a non-convex object; a
  finger keeps one piece from a step to the next, so it never passes through the object.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import Polygon, box

from vimiqp.errors import GeometryError
from vimiqp.geometry.collision import free_space
from vimiqp.geometry.regions import convex_pieces
from vimiqp.scenario import Scenario


@dataclass(frozen=True)
class HalfPlanes:
    """The convex set {p : A p <= b} (A: k x 2, b: k), metres."""

    A: np.ndarray  # noqa: N815 - the usual name of a constraint matrix
    b: np.ndarray


def halfplanes_of(polygon: Polygon) -> HalfPlanes:
    """Half-plane form of a convex polygon (rows normalised to unit normals)."""
    pts = np.asarray(shapely.normalize(polygon).exterior.coords)[:-1]
    if shapely.Polygon(pts).exterior.is_ccw is False:
        pts = pts[::-1]
    rows, rhs = [], []
    for i in range(len(pts)):
        a, b = pts[i], pts[(i + 1) % len(pts)]
        d = b - a
        length = float(np.hypot(*d))
        if length < 1e-12:
            continue
        outward = np.array([d[1], -d[0]]) / length  # right of a CCW edge points out
        rows.append(outward)
        rhs.append(float(outward @ a))
    return HalfPlanes(np.array(rows), np.array(rhs))


def world_pieces(scenario: Scenario, workspace: Polygon, finger_radius: float
                 ) -> tuple[HalfPlanes, ...]:
    """Convex pieces of the finger's free space that reach into ``workspace`` (world frame).

    The pieces are cut from the whole free space, not from its part in the workspace, so
    that consecutive (incremental) solves see the same pieces: a finger that moved from
    one piece to the next in one solve can do so again in the next."""
    free = free_space(scenario.environment).buffer(-finger_radius, join_style="mitre")
    pieces = [p for p in convex_pieces(free)
              if p.area > 1e-10 and p.intersection(workspace).area > 1e-10]
    if not pieces:
        raise GeometryError("the fingers have no free space near the object")
    return tuple(halfplanes_of(p) for p in pieces)


def object_pieces(vertices: tuple[tuple[float, float], ...]) -> tuple[HalfPlanes, ...]:
    """Body-frame pieces of the plane outside the object (hull facets' outer half-planes
    and the convex pieces of the pockets of a non-convex outline)."""
    outline = Polygon(vertices)
    hull = outline.convex_hull
    hull_pts = np.asarray(shapely.normalize(hull).exterior.coords)[:-1]
    if not Polygon(hull_pts).exterior.is_ccw:
        hull_pts = hull_pts[::-1]
    out = []
    for i in range(len(hull_pts)):
        a, b = hull_pts[i], hull_pts[(i + 1) % len(hull_pts)]
        d = b - a
        inward = np.array([-d[1], d[0]]) / np.hypot(*d)
        # outside (or on) the facet line: inward . (p - a) <= 0
        out.append(HalfPlanes(inward[None, :], np.array([float(inward @ a)])))
    pockets = hull.difference(outline)
    for piece in convex_pieces(pockets) if not pockets.is_empty else ():
        if piece.area > 1e-10:
            out.append(halfplanes_of(piece))
    return tuple(out)


def workspace_box(scenario: Scenario, poses: np.ndarray, margin: float) -> Polygon:
    """Box around everything the object sweeps, grown by ``margin`` (m): fingers stay near."""
    reach = scenario.object.radius + margin
    ox, oy = np.asarray(scenario.object.com)
    xs, ys = [], []
    for x, y, th in poses:
        c, s = np.cos(th), np.sin(th)
        xs.append(x + c * ox - s * oy)
        ys.append(y + s * ox + c * oy)
    return box(min(xs) - reach, min(ys) - reach, max(xs) + reach, max(ys) + reach)
