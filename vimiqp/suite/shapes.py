"""Object outlines of the generated suite and the poses in which they rest on a floor.

Outlines are in the body frame (metres), counter-clockwise, with the body origin at the
area centroid (to the 1e-7 m rounding of the vertices), so the centre of mass is the
origin. Angles are degrees (the scenario file's unit) unless a name says radians.

A *resting facet* is an edge of the outline's convex hull whose outward normal can be
turned to point straight down (-y) and over which the centre of mass stands: its
projection onto the edge lies at least ``STABLE_MARGIN`` of the edge's length from
either end. Turned so, the object stands on a flat floor without help.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import shapely

from vimiqp.geometry.polygons import Point, centroid, counter_clockwise

__all__ = ["SHAPE_KINDS", "STABLE_MARGIN", "Facet", "Shape", "make_shape", "rotated",
           "extent", "resting_facets", "turn_between", "world_vertices"]

STABLE_MARGIN = 0.1  # fraction of a facet's length the centre of mass keeps from its ends
# Body vertices are rounded to 1e-7 m, orientations to 1e-6 degrees: a facet turned down
# then lies level to about 2e-7 m, far within the 1e-4 m at which a contact counts.
DIGITS = 7
ANGLE_DIGITS = 6
SHAPE_KINDS = ("rectangle", "square", "triangle", "hexagon", "L", "T", "hourglass")


@dataclass(frozen=True)
class Shape:
    """An object outline: its kind, the sizes that made it (name -> metres) and its
    counter-clockwise body-frame vertices (m) about the centroid."""

    kind: str
    sizes: tuple[tuple[str, float], ...]
    vertices: tuple[Point, ...]

    @property
    def radius(self) -> float:
        """Largest distance of a vertex from the body origin (m): every orientation of the
        object about its origin stays inside the disc of this radius."""
        return max(math.hypot(x, y) for x, y in self.vertices)

    def describe(self) -> str:
        """``kind a=0.21 b=0.4`` (sizes in metres)."""
        return " ".join([self.kind] + [f"{k}={v:g}" for k, v in self.sizes])


@dataclass(frozen=True)
class Facet:
    """A resting facet: the orientation (degrees) that puts it on the floor, its hull
    vertices ``(a, b)`` (body frame, m; a then b counter-clockwise) and its length (m)."""

    theta_deg: float
    a: Point
    b: Point
    length: float


def _uniform(rng: np.random.Generator, low: float, high: float) -> float:
    return round(float(rng.uniform(low, high)), 3)


def _rectangle(rng: np.random.Generator) -> tuple[dict[str, float], list[Point]]:
    w, h = _uniform(rng, 0.14, 0.24), _uniform(rng, 0.35, 0.65)
    return {"w": w, "h": h}, [(0, 0), (w, 0), (w, h), (0, h)]


def _square(rng: np.random.Generator) -> tuple[dict[str, float], list[Point]]:
    s = _uniform(rng, 0.18, 0.40)
    return {"side": s}, [(0, 0), (s, 0), (s, s), (0, s)]


def _triangle(rng: np.random.Generator) -> tuple[dict[str, float], list[Point]]:
    """A right triangle, legs along +x and +y from the right-angled corner."""
    a, b = _uniform(rng, 0.22, 0.40), _uniform(rng, 0.22, 0.40)
    return {"a": a, "b": b}, [(0, 0), (a, 0), (0, b)]


def _hexagon(rng: np.random.Generator) -> tuple[dict[str, float], list[Point]]:
    """A regular hexagon of circumradius r, one flat side down."""
    r = _uniform(rng, 0.10, 0.20)
    return {"r": r}, [(r * math.cos(math.radians(60 * k)), r * math.sin(math.radians(60 * k)))
                      for k in range(6)]


def _ell(rng: np.random.Generator) -> tuple[dict[str, float], list[Point]]:
    """An L: a w x t foot and an t x h upright arm sharing the corner at the origin."""
    w, h = _uniform(rng, 0.25, 0.40), _uniform(rng, 0.35, 0.55)
    t = _uniform(rng, 0.08, 0.14)
    return {"w": w, "h": h, "t": t}, [(0, 0), (w, 0), (w, t), (t, t), (t, h), (0, h)]


def _tee(rng: np.random.Generator) -> tuple[dict[str, float], list[Point]]:
    """A T: a bar (bar x bar_t) with a stem (stem_w x stem_h) standing on its middle."""
    bar, bar_t = _uniform(rng, 0.35, 0.60), _uniform(rng, 0.10, 0.16)
    stem_w, stem_h = _uniform(rng, 0.10, 0.16), _uniform(rng, 0.20, 0.45)
    b, s = bar / 2, stem_w / 2
    return ({"bar": bar, "bar_t": bar_t, "stem_w": stem_w, "stem_h": stem_h},
            [(-b, 0), (b, 0), (b, bar_t), (s, bar_t), (s, bar_t + stem_h),
             (-s, bar_t + stem_h), (-s, bar_t), (-b, bar_t)])


def _hourglass(rng: np.random.Generator) -> tuple[dict[str, float], list[Point]]:
    """Two trapezoids joined at a waist: w wide at top and bottom, h high, waist wide."""
    w, h = _uniform(rng, 0.20, 0.35), _uniform(rng, 0.30, 0.55)
    waist = round(w * float(rng.uniform(0.35, 0.70)), 3)
    return ({"w": w, "h": h, "waist": waist},
            [(-w / 2, 0), (w / 2, 0), (waist / 2, h / 2), (w / 2, h), (-w / 2, h),
             (-waist / 2, h / 2)])


_BUILDERS: dict[str, Callable[[np.random.Generator],
                              tuple[dict[str, float], list[Point]]]] = {
    "rectangle": _rectangle, "square": _square, "triangle": _triangle, "hexagon": _hexagon,
    "L": _ell, "T": _tee, "hourglass": _hourglass}


def make_shape(kind: str, rng: np.random.Generator) -> Shape:
    """A shape of ``kind`` (one of ``SHAPE_KINDS``) with sizes drawn from ``rng``."""
    sizes, outline = _BUILDERS[kind](rng)
    return _centred(kind, tuple(sizes.items()), outline)


def _centred(kind: str, sizes: tuple[tuple[str, float], ...],
             outline: Sequence[Point]) -> Shape:
    cx, cy = centroid(outline)
    pts = counter_clockwise([(round(x - cx, DIGITS) + 0.0, round(y - cy, DIGITS) + 0.0)
                             for x, y in outline])
    return Shape(kind, sizes, pts)


def rotated(shape: Shape, theta_deg: float) -> Shape:
    """The same object with its body frame turned so that the old orientation
    ``theta_deg`` is the new orientation 0 (vertices rounded again)."""
    c, s = math.cos(math.radians(theta_deg)), math.sin(math.radians(theta_deg))
    pts = [(round(c * x - s * y, DIGITS) + 0.0, round(s * x + c * y, DIGITS) + 0.0)
           for x, y in shape.vertices]
    return Shape(shape.kind, shape.sizes, counter_clockwise(pts))


def world_vertices(vertices: Sequence[Point], x: float, y: float,
                   theta_deg: float) -> np.ndarray:
    """Body vertices placed at the pose (m, m, degrees): an (n, 2) array in the world frame."""
    t = math.radians(theta_deg)
    rot = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    return np.asarray(vertices, dtype=float) @ rot.T + (x, y)


def extent(shape: Shape, theta_deg: float) -> tuple[float, float, float, float]:
    """(min x, min y, max x, max y) of the object at orientation ``theta_deg`` with its
    origin at the world origin (m)."""
    pts = world_vertices(shape.vertices, 0.0, 0.0, theta_deg)
    return (float(pts[:, 0].min()), float(pts[:, 1].min()), float(pts[:, 0].max()),
            float(pts[:, 1].max()))


def _normal_angle(a: Point, b: Point) -> float:
    """Direction (degrees) of the outward normal of the counter-clockwise edge a -> b."""
    return math.degrees(math.atan2(-(b[0] - a[0]), b[1] - a[1]))


def _wrap(angle_deg: float) -> float:
    """The angle in (-180, 180], rounded to ``ANGLE_DIGITS``."""
    wrapped = round((angle_deg + 180.0) % 360.0 - 180.0, ANGLE_DIGITS) + 0.0
    return 180.0 if wrapped == -180.0 else wrapped


def turn_between(first_deg: float, second_deg: float) -> float:
    """The turn (degrees, in (-180, 180]) from orientation ``first_deg`` to ``second_deg``."""
    return _wrap(second_deg - first_deg)


def resting_facets(shape: Shape) -> list[Facet]:
    """Every resting facet of the shape, in counter-clockwise order around its hull."""
    hull = shapely.convex_hull(shapely.Polygon(shape.vertices)).exterior.coords[:-1]
    ring = counter_clockwise([(float(x), float(y)) for x, y in hull])
    com = np.asarray(centroid(shape.vertices))
    facets = []
    for a, b in zip(ring, ring[1:] + ring[:1], strict=True):
        edge = np.subtract(b, a)
        length = float(np.hypot(*edge))
        along = float(np.dot(com - a, edge)) / length**2
        if STABLE_MARGIN <= along <= 1 - STABLE_MARGIN:
            facets.append(Facet(_wrap(-90.0 - _normal_angle(a, b)), a, b, length))
    return facets
