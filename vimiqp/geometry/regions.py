"""Convex decomposition of planar regions (paper Sec. IV-A.1, "Segmentation").

The paper segments each C-free slice with a Delaunay triangulation and uses every
triangle as a roadmap node; the authors' code does the same (original-implementation.md
§1). Thin triangles make a large graph of tiny nodes, so we triangulate with a
*constrained* Delaunay triangulation (no Steiner points, holes allowed) and then merge
adjacent pieces greedily while the union stays convex (Hertel-Mehlhorn). The result is at
most four times the optimal number of convex pieces and is exact: the pieces tile the input.

Coordinates are whatever frame the input uses (metres); pieces are counter-clockwise.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from vimiqp.errors import GeometryError

log = logging.getLogger(__name__)

MIN_PIECE_AREA = 1e-12  # m^2: pieces smaller than this are numerical dust, not regions
CONVEX_TOLERANCE = 1e-12  # relative cross product still counted as a straight angle
COVER_TOLERANCE = 1e-9  # relative area mismatch that means the pieces do not tile the input

Cycle = list[int]


def convex_pieces(geometry: BaseGeometry) -> tuple[Polygon, ...]:
    """Split a (multi)polygon, holes allowed, into convex, counter-clockwise pieces.

    Constrained Delaunay triangulation of each polygon, then a greedy merge of pieces
    sharing an edge whenever their union is convex. The pieces have area > 1e-12 and
    cover the input exactly (checked: a mismatch raises GeometryError).
    """
    pieces: list[Polygon] = []
    for polygon in polygons_of(geometry):
        pieces.extend(_pieces_of_polygon(polygon))
    _check_cover(geometry, pieces)
    return tuple(pieces)


def polygons_of(geometry: BaseGeometry) -> tuple[Polygon, ...]:
    """The non-empty polygons inside any shapely geometry (lines and points dropped)."""
    if geometry.is_empty:
        return ()
    if isinstance(geometry, Polygon):
        return (geometry,)
    parts = getattr(geometry, "geoms", ())
    return tuple(p for part in parts for p in polygons_of(part))


def _pieces_of_polygon(polygon: Polygon) -> list[Polygon]:
    triangles = shapely.constrained_delaunay_triangles(polygon)
    coords = shapely.get_coordinates(triangles.geoms)  # 4 rows per closed triangle
    if len(coords) == 0:
        return []
    vertex_ids, points = _index_vertices(coords.reshape(-1, 4, 2)[:, :3, :])
    cycles = [_ccw_triangle(tri, points) for tri in vertex_ids]
    merged = _merge_convex(cycles, points)
    out = [Polygon(points[_drop_straight(c, points)]) for c in merged]
    return [p for p in out if p.area > MIN_PIECE_AREA]


def _index_vertices(triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Integer ids for the triangle corners: equal coordinates share an id.

    The triangulation adds no Steiner points, so a shared edge repeats the same
    floating-point coordinates exactly and equality is the right test.
    """
    flat = triangles.reshape(-1, 2)
    points, inverse = np.unique(flat, axis=0, return_inverse=True)
    return inverse.reshape(-1, 3), points


def _ccw_triangle(tri: np.ndarray, points: np.ndarray) -> Cycle:
    a, b, c = (int(v) for v in tri)
    return [a, b, c] if _cross(points[a], points[b], points[c]) >= 0 else [a, c, b]


def _cross(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    """z of (b - a) x (c - b): positive for a left (convex, CCW) turn at b."""
    return float((b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]))


def _turns_left(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> bool:
    """Convex or straight turn at b, with a tolerance relative to the edge lengths."""
    scale = float(np.linalg.norm(b - a) * np.linalg.norm(c - b))
    return _cross(a, b, c) >= -CONVEX_TOLERANCE * scale


def _merge_convex(cycles: list[Cycle], points: np.ndarray) -> list[Cycle]:
    """Hertel-Mehlhorn: drop interior edges, longest first, while both sides stay convex.

    One pass suffices: merging only widens the angles at the ends of later diagonals'
    neighbours, so a diagonal rejected once stays rejected.
    """
    owner: dict[tuple[int, int], int] = {}
    for k, cycle in enumerate(cycles):
        for u, v in _edges(cycle):
            owner[(u, v)] = k
    diagonals = [(u, v) for (u, v) in owner if u < v and (v, u) in owner]
    diagonals.sort(key=lambda e: -float(np.linalg.norm(points[e[0]] - points[e[1]])))
    alive: dict[int, Cycle] = dict(enumerate(cycles))
    for u, v in diagonals:
        a, b = owner.get((u, v)), owner.get((v, u))
        if a is None or b is None or a == b:
            continue
        merged = _try_merge(alive[a], alive[b], u, v, points)
        if merged is None:
            continue
        del owner[(u, v)], owner[(v, u)]
        for edge in _edges(alive.pop(b)):
            if edge in owner:
                owner[edge] = a
        alive[a] = merged
    return list(alive.values())


def _edges(cycle: Cycle) -> Iterable[tuple[int, int]]:
    return zip(cycle, cycle[1:] + cycle[:1], strict=True)


def _try_merge(first: Cycle, second: Cycle, u: int, v: int, points: np.ndarray) -> Cycle | None:
    """The union of two CCW cycles sharing edge u->v (in first) if it is convex, else None."""
    path_a = _rotate_to(first, v)  # v, ..., u: first without the edge u->v
    path_b = _rotate_to(second, u)  # u, ..., v: second without the edge v->u
    if path_a[-1] != u or path_b[-1] != v:
        return None  # the edge is not where it should be (degenerate input); keep both
    ok_u = _turns_left(points[path_a[-2]], points[u], points[path_b[1]])
    ok_v = _turns_left(points[path_b[-2]], points[v], points[path_a[1]])
    return path_a[:-1] + path_b[:-1] if ok_u and ok_v else None


def _rotate_to(cycle: Cycle, start: int) -> Cycle:
    k = cycle.index(start)
    return cycle[k:] + cycle[:k]


def _drop_straight(cycle: Cycle, points: np.ndarray) -> list[int]:
    """Remove vertices where the boundary runs straight on (left by merged triangles)."""
    n = len(cycle)
    keep = []
    for k in range(n):
        a, b, c = points[cycle[k - 1]], points[cycle[k]], points[cycle[(k + 1) % n]]
        scale = float(np.linalg.norm(b - a) * np.linalg.norm(c - b))
        if abs(_cross(a, b, c)) > CONVEX_TOLERANCE * scale:
            keep.append(cycle[k])
    return keep if len(keep) >= 3 else cycle


def _check_cover(geometry: BaseGeometry, pieces: list[Polygon]) -> None:
    target = sum(p.area for p in polygons_of(geometry))
    total = sum(p.area for p in pieces)
    if abs(total - target) > COVER_TOLERANCE * max(target, 1.0):
        raise GeometryError(
            f"convex decomposition lost area: pieces {total:.12g} m^2 vs region {target:.12g} m^2"
        )
