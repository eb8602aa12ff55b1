"""Small exact polygon helpers on plain coordinate tuples (no shapely needed).

Points are ``(x, y)`` in metres. Polygons are sequences of vertices, listed once
(not closed), counter-clockwise unless a function says otherwise.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

Point = tuple[float, float]


def signed_area(vertices: Sequence[Point]) -> float:
    """Shoelace area: positive for counter-clockwise polygons (m^2)."""
    v = np.asarray(vertices, dtype=float)
    x, y = v[:, 0], v[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def counter_clockwise(vertices: Sequence[Point]) -> tuple[Point, ...]:
    """The same polygon, listed counter-clockwise."""
    pts = tuple((float(x), float(y)) for x, y in vertices)
    return pts if signed_area(pts) > 0 else pts[::-1]


def centroid(vertices: Sequence[Point]) -> Point:
    """Area centroid of a simple polygon (the centre of mass at uniform density)."""
    v = np.asarray(vertices, dtype=float)
    x, y = v[:, 0], v[:, 1]
    cross = x * np.roll(y, -1) - np.roll(x, -1) * y
    a = 0.5 * float(np.sum(cross))
    cx = float(np.sum((x + np.roll(x, -1)) * cross)) / (6 * a)
    cy = float(np.sum((y + np.roll(y, -1)) * cross)) / (6 * a)
    return (cx, cy)


def polar_moment_about_centroid(vertices: Sequence[Point]) -> float:
    """Polar second moment of area about the centroid, J = Ix + Iy (m^4)."""
    cx, cy = centroid(vertices)
    v = np.asarray(vertices, dtype=float) - (cx, cy)
    x, y = v[:, 0], v[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    ix = np.sum(cross * (y * y + y * yn + yn * yn)) / 12.0
    iy = np.sum(cross * (x * x + x * xn + xn * xn)) / 12.0
    return abs(float(ix + iy))


def inertia_about_centroid(vertices: Sequence[Point], mass: float) -> float:
    """Moment of inertia (kg m^2) of a uniform lamina of the given mass about its centroid."""
    return mass * polar_moment_about_centroid(vertices) / abs(signed_area(vertices))


def radius_of_gyration(vertices: Sequence[Point]) -> float:
    """sqrt(J / A): the length that turns an angle into an equivalent distance (m)."""
    return math.sqrt(polar_moment_about_centroid(vertices) / abs(signed_area(vertices)))


def rotation(theta: float) -> np.ndarray:
    """2x2 counter-clockwise rotation matrix for ``theta`` radians."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def to_world(body_points: np.ndarray, pose: Sequence[float]) -> np.ndarray:
    """World coordinates of body-frame points (N x 2) at pose (x, y, theta)."""
    x, y, theta = pose
    return np.asarray(body_points, dtype=float) @ rotation(theta).T + (x, y)
