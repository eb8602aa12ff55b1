"""The eight task classes of the generated suite: one builder each, from a random generator
and an object kind to a ``GeneratedTask``. Why each class has a solution is argued in
``vimiqp.suite.generate``'s docstring; the numbers that argument rests on are recorded in
each task's ``facts``.

Every length is metres in the world frame; orientations are degrees (the scenario file's
unit). Sagittal worlds have their floor at y = 0; each object's body frame is turned so
that its start orientation is 0 with a resting facet down (``shapes.rotated``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from vimiqp.errors import VimiqpError
from vimiqp.geometry.polygons import Point
from vimiqp.suite.shapes import (
    Facet,
    Shape,
    extent,
    make_shape,
    resting_facets,
    rotated,
    turn_between,
)

__all__ = ["CLASSES", "GeneratedTask", "GeneratorError", "build_task"]

Pose3 = tuple[float, float, float]  # x (m), y (m), theta (degrees)
# a builder's task parts (shape, boundary, obstacles, start, goal) and its facts
Parts = tuple[dict[str, Any], dict[str, float]]
MAX_TURN_DEG = 90.0  # the default slice range is [-90, 90] degrees


class GeneratorError(VimiqpError):
    """A class cannot be built with the object asked for (a generator bug, not bad luck)."""


@dataclass(frozen=True)
class GeneratedTask:
    """One generated scenario: its class, object, world, start and goal poses, and the
    geometric facts (name -> metres or degrees) its solution argument rests on."""

    name: str
    task_class: str
    plane: str
    shape: Shape
    boundary: tuple[Point, ...]
    obstacles: tuple[tuple[Point, ...], ...]
    start: Pose3
    goal: Pose3
    facts: tuple[tuple[str, float], ...]

    def fact(self, key: str) -> float:
        """The recorded fact ``key``."""
        return dict(self.facts)[key]


def _draw(rng: np.random.Generator, low: float, high: float) -> float:
    return round(float(rng.uniform(low, high)), 3)


def _up(value: float) -> float:
    """Rounded up to 1e-6 m: a pose resting on a surface never sinks into it."""
    return math.ceil(value * 1e6 - 1e-6) / 1e6


def _rest(shape: Shape, theta: float, floor: float, left: float) -> Pose3:
    """The pose at orientation ``theta`` that stands on y = ``floor`` with its leftmost
    point at x = ``left``."""
    x0, y0, _, _ = extent(shape, theta)
    return (round(left - x0, 6), _up(floor - y0), theta)


def _box(x0: float, y0: float, x1: float, y1: float) -> list[Point]:
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def _mm(value: float) -> float:
    """Rounded to the millimetre (world coordinates of the environment)."""
    return round(value, 3) + 0.0


def _start_facet(shape: Shape, rng: np.random.Generator) -> Shape:
    """The object turned so that a random resting facet is down at orientation 0."""
    facets = resting_facets(shape)
    return rotated(shape, facets[int(rng.integers(len(facets)))].theta_deg)


def _turns(shape: Shape) -> list[Facet]:
    """The resting facets reachable within the slice range from orientation 0."""
    return [f for f in resting_facets(shape) if abs(f.theta_deg) <= MAX_TURN_DEG]


def _height(shape: Shape, theta: float) -> float:
    _, y0, _, y1 = extent(shape, theta)
    return y1 - y0


def _width(shape: Shape, theta: float) -> float:
    x0, _, x1, _ = extent(shape, theta)
    return x1 - x0


def push_floor(rng: np.random.Generator, shape: Shape) -> Parts:
    """Slide along a flat floor, same orientation."""
    shape = _start_facet(shape, rng)
    distance = _draw(rng, 0.25, 0.6) * (1 if rng.random() < 0.5 else -1)
    width, margin = _width(shape, 0.0), _draw(rng, 0.1, 0.3)
    first = -0.5 * (abs(distance) + width)  # leftmost point of the left-hand pose
    start_left = first if distance > 0 else first + abs(distance)
    start = _rest(shape, 0.0, 0.0, start_left)
    goal = _rest(shape, 0.0, 0.0, start_left + distance)
    top = max(0.8, 2 * shape.radius + 0.2)
    boundary = _box(_mm(first - margin), 0.0, _mm(-first + margin), _mm(top))
    return (dict(shape=shape, boundary=boundary, start=start, goal=goal),
            {"distance_m": distance, "height_m": _height(shape, 0.0), "ceiling_m": _mm(top)})


def _adjacent_pairs(shape: Shape) -> list[tuple[Facet, Facet, Point]]:
    """(from, to, shared hull vertex) for resting facets next to each other on the hull
    whose orientations differ by at most the slice range's reach."""
    facets = resting_facets(shape)
    pairs = []
    for f in facets:
        for g in facets:
            turn = turn_between(f.theta_deg, g.theta_deg)
            shared = f.b if f.b == g.a else f.a if f.a == g.b else None
            if f is not g and shared is not None and abs(turn) <= MAX_TURN_DEG:
                pairs.append((f, g, shared))
    return pairs


def pivot_corner(rng: np.random.Generator, shape: Shape) -> Parts:
    """Tip over one hull corner onto the neighbouring resting facet."""
    pairs = _adjacent_pairs(shape)
    if not pairs:
        raise GeneratorError(f"{shape.kind}: no two neighbouring resting facets")
    first, second, corner = pairs[int(rng.integers(len(pairs)))]
    turned = rotated(shape, first.theta_deg)
    c, s = math.cos(math.radians(first.theta_deg)), math.sin(math.radians(first.theta_deg))
    pivot_body = np.array([c * corner[0] - s * corner[1], s * corner[0] + c * corner[1]])
    # the second facet in the turned (re-rounded) body frame: the one nearest its old turn
    wanted = turn_between(first.theta_deg, second.theta_deg)
    turn = min((f.theta_deg for f in resting_facets(turned)), key=lambda t: abs(t - wanted))
    pivot_body = np.array(min(turned.vertices, key=lambda v: math.dist(v, pivot_body)))
    start = _rest(turned, 0.0, 0.0, -0.5 * _width(turned, 0.0) + _draw(rng, -0.2, 0.2))
    pivot = np.array(start[:2]) + pivot_body  # the corner in the world, on the floor
    t = math.radians(turn)
    rot = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    gx, gy = pivot - rot @ pivot_body
    goal = (round(float(gx), 6), _up(-extent(turned, turn)[1]), turn)
    reach = max(math.dist(pivot_body, v) for v in turned.vertices)  # swept disc's radius
    margin = _draw(rng, 0.1, 0.3)
    lo = min(pivot[0] - reach, start[0] + extent(turned, 0)[0]) - margin
    hi = max(pivot[0] + reach, start[0] + extent(turned, 0)[2]) + margin
    top = reach + margin
    return (dict(shape=turned, boundary=_box(_mm(lo), 0.0, _mm(hi), _mm(top)), start=start,
                 goal=goal),
            {"turn_deg": turn, "pivot_reach_m": reach, "ceiling_m": _mm(top)})


def _goal_turn(shape: Shape, rng: np.random.Generator, keep: float) -> float:
    """The goal's orientation: 0 with probability ``keep``, else another resting facet."""
    others = [f.theta_deg for f in _turns(shape) if f.theta_deg != 0.0]
    if not others or rng.random() < keep:
        return 0.0
    return others[int(rng.integers(len(others)))]


def lift_step(rng: np.random.Generator, shape: Shape) -> Parts:
    """From the floor up onto a step."""
    shape = _start_facet(shape, rng)
    rise, turn = _draw(rng, 0.10, 0.30), _goal_turn(shape, rng, 0.5)
    start = _rest(shape, 0.0, 0.0, -_width(shape, 0.0) - _draw(rng, 0.1, 0.3))
    goal = _rest(shape, turn, rise, _draw(rng, 0.05, 0.2))
    lo = start[0] + extent(shape, 0.0)[0] - _draw(rng, 0.1, 0.3)
    hi = goal[0] + extent(shape, turn)[2] + _draw(rng, 0.1, 0.3)
    room = 2 * shape.radius + 0.1
    hi = max(hi, room)  # the disc the object turns in fits above the step
    top = rise + room + _draw(rng, 0.0, 0.2)
    boundary = [(_mm(lo), 0.0), (0.0, 0.0), (0.0, rise), (_mm(hi), rise), (_mm(hi), _mm(top)),
                (_mm(lo), _mm(top))]
    return (dict(shape=shape, boundary=boundary, start=start, goal=goal),
            {"step_m": rise, "turn_deg": turn, "headroom_m": _mm(top) - rise})


def insert_slot(rng: np.random.Generator, shape: Shape) -> Parts:
    """From the floor into a slot in the right wall (peg-in-wall)."""
    shape = _start_facet(shape, rng)
    turn = _goal_turn(shape, rng, 0.25)
    thickness = _height(shape, turn)
    clearance, sill = _draw(rng, 0.005, 0.03), _draw(rng, 0.25, 0.45)
    gap = round(thickness + clearance, 3)
    length = _width(shape, turn)
    inside = _draw(rng, 0.6, 0.85)  # more than half: the centre of mass rests on the sill
    goal = _rest(shape, turn, sill, -(1 - inside) * length)
    if goal[0] < 0.15 * length:  # the centre of mass (the origin) rests on the sill
        goal = _rest(shape, turn, sill, 0.15 * length + extent(shape, turn)[0])
        inside = round(1 - max(0.0, -(goal[0] + extent(shape, turn)[0])) / length, 3)
    end = goal[0] + extent(shape, turn)[2] + _draw(rng, 0.05, 0.2)
    room = 2 * shape.radius + 0.1
    start = _rest(shape, 0.0, 0.0, -_width(shape, 0.0) - _draw(rng, 0.1, 0.3))
    lo = min(start[0] + extent(shape, 0.0)[0] - _draw(rng, 0.1, 0.3), -room)
    top = max(sill + gap + _draw(rng, 0.1, 0.3), room)
    boundary = [(_mm(lo), 0.0), (0.0, 0.0), (0.0, sill), (_mm(end), sill),
                (_mm(end), _mm(sill + gap)), (0.0, _mm(sill + gap)), (0.0, _mm(top)),
                (_mm(lo), _mm(top))]
    return (dict(shape=shape, boundary=boundary, start=start, goal=goal),
            {"clearance_m": round(gap - thickness, 6), "slot_m": gap, "sill_m": sill,
             "inserted_fraction": inside, "turn_deg": turn})


def pull_hole(rng: np.random.Generator, shape: Shape) -> Parts:
    """Out of a hole it stands in, then down on the floor beside it (unpeg)."""
    shape = _start_facet(shape, rng)
    turn = _goal_turn(shape, rng, 0.2)
    height, clearance = _height(shape, 0.0), _draw(rng, 0.02, 0.07)
    half = round((_width(shape, 0.0) + clearance) / 2, 4)
    out = _draw(rng, 0.15, 0.4)  # fraction of the height above the floor
    depth = round(height * (1 - out), 3)
    start = _rest(shape, 0.0, -depth, -_width(shape, 0.0) / 2)
    goal = _rest(shape, turn, 0.0, half + _draw(rng, 0.1, 0.3))
    room = 2 * shape.radius + 0.1
    right = max(goal[0] + extent(shape, turn)[2] + _draw(rng, 0.1, 0.3), half + room)
    left = -half - _draw(rng, 0.3, 0.6)
    top = max(height - depth, 0.0) + room + _draw(rng, 0.0, 0.2)
    boundary = [(_mm(right), 0.0), (_mm(right), _mm(top)), (_mm(left), _mm(top)),
                (_mm(left), 0.0), (-half, 0.0), (-half, -depth), (half, -depth), (half, 0.0)]
    return (dict(shape=shape, boundary=boundary, start=start, goal=goal),
            {"clearance_m": round(2 * half - _width(shape, 0.0), 6), "depth_m": depth,
             "out_fraction": out, "turn_deg": turn})


def _pass_facets(shape: Shape) -> tuple[float, float]:
    """(stand, pass): body-frame orientations of the tallest resting facet and of the
    flattest one within the slice range's reach of it."""
    facets = resting_facets(shape)
    best: tuple[float, float, float] | None = None
    for f in facets:
        for g in facets:
            if abs(turn_between(f.theta_deg, g.theta_deg)) <= MAX_TURN_DEG:
                gain = _height(shape, f.theta_deg) - _height(shape, g.theta_deg)
                if best is None or gain > best[0] + 1e-9:
                    best = (gain, f.theta_deg, g.theta_deg)
    if best is None:
        raise GeneratorError(f"{shape.kind}: no resting facet")
    return best[1], best[2]


def _gap_world(rng: np.random.Generator, shape: Shape, traversal: bool) -> Parts:
    stand, flat = _pass_facets(shape)
    shape = rotated(shape, stand)
    wanted = turn_between(stand, flat)
    turn = min((f.theta_deg for f in resting_facets(shape)), key=lambda t: abs(t - wanted))
    thickness = _height(shape, turn)
    clearance, low = _draw(rng, 0.01, 0.04), _draw(rng, 0.2, 0.35)
    high = round(low + thickness + clearance, 3)
    wedge, radius = _draw(rng, 0.2, 0.3), shape.radius
    side = wedge + 2 * radius + _draw(rng, 0.1, 0.25)
    top = _mm(max(high + _draw(rng, 0.2, 0.4), 2 * radius + 0.1, _height(shape, 0) + 0.15))
    centre = wedge + radius + 0.05
    if traversal:
        y = round(top / 2, 6)
        start, goal = (round(-centre, 6), y, 0.0), (round(centre, 6), y, 0.0)
    else:
        half = _width(shape, 0.0) / 2
        start = _rest(shape, 0.0, 0.0, -centre - half)
        goal = _rest(shape, 0.0, 0.0, centre - half)
    side = _mm(side)
    boundary = [(side, 0.0), (side, top), (wedge, top), (0.0, high), (-wedge, top),
                (-side, top), (-side, 0.0), (-wedge, 0.0), (0.0, low), (wedge, 0.0)]
    return (dict(shape=shape, boundary=boundary, start=start, goal=goal),
            {"clearance_m": round(high - low - thickness, 6), "gap_m": round(high - low, 3),
             "stand_height_m": _height(shape, 0.0), "pass_turn_deg": turn})


def gap_sagittal(rng: np.random.Generator, shape: Shape) -> Parts:
    """Through the gap between two wedges, turned flat to fit (corridor, sagittal)."""
    return _gap_world(rng, shape, traversal=False)


def gap_traversal(rng: np.random.Generator, shape: Shape) -> Parts:
    """The same gap on a table seen from above."""
    return _gap_world(rng, shape, traversal=True)


def table_obstacles(rng: np.random.Generator, shape: Shape) -> Parts:
    """Across a table, around one or two bars that block the straight way."""
    shape = _start_facet(shape, rng)
    radius, count = shape.radius, 1 + int(rng.integers(2))
    passage = round(2 * radius + _draw(rng, 0.06, 0.15), 3)
    slit = _draw(rng, 0.02, 0.04)  # narrower than any object, so no way through
    span = round(2 * radius + _draw(rng, 0.1, 0.3), 3)  # each bar is longer than the object
    depth = round(span + passage + slit, 3)
    thick = [_draw(rng, 0.06, 0.15) for _ in range(count)]
    spacing = 2 * radius + _draw(rng, 0.1, 0.2) + max(thick)
    xs = [0.0] if count == 1 else [-spacing / 2, spacing / 2]
    obstacles = []
    for k, (x, t) in enumerate(zip(xs, thick, strict=True)):
        y0, y1 = (slit, slit + span) if k % 2 == 0 else (passage, passage + span)
        obstacles.append(_box(_mm(x - t / 2), _mm(y0), _mm(x + t / 2), _mm(y1)))
    reach = xs[-1] + max(thick) / 2 + radius + _draw(rng, 0.05, 0.2)
    side = _mm(reach + radius + _draw(rng, 0.1, 0.2))
    turn = float(15 * int(rng.integers(-6, 7)))
    # Start and goal heights in the first bar's band: every point of the straight line
    # between them is at such a height, so that line runs into the first bar.
    ys = [_draw(rng, radius + 0.02, slit + span) for _ in range(2)]
    return (dict(shape=shape, boundary=_box(-side, 0.0, side, depth),
                 obstacles=[tuple(o) for o in obstacles],
                 start=(round(-reach, 6), ys[0], 0.0), goal=(round(reach, 6), ys[1], turn)),
            {"passage_m": passage, "radius_m": radius, "slit_m": slit,
             "obstacles": float(count), "turn_deg": turn})


Builder = Callable[[np.random.Generator, Shape], Parts]
# class -> (plane, builder, object kinds it is built with, cycled)
CLASSES: dict[str, tuple[str, Builder, tuple[str, ...]]] = {
    "push-floor": ("sagittal", push_floor,
                   ("rectangle", "square", "triangle", "hexagon", "L", "T", "hourglass")),
    "pivot-corner": ("sagittal", pivot_corner,
                     ("rectangle", "square", "triangle", "hexagon", "L", "hourglass")),
    "lift-step": ("sagittal", lift_step,
                  ("rectangle", "square", "hexagon", "L", "T", "hourglass")),
    "insert-slot": ("sagittal", insert_slot,
                    ("rectangle", "square", "hexagon", "L", "T", "hourglass")),
    "pull-hole": ("sagittal", pull_hole, ("rectangle", "square", "hexagon", "L", "hourglass")),
    "gap-sagittal": ("sagittal", gap_sagittal, ("rectangle", "L", "hourglass", "square")),
    "gap-traversal": ("traversal", gap_traversal,
                      ("rectangle", "triangle", "L", "T", "hourglass")),
    "table-obstacles": ("traversal", table_obstacles,
                        ("rectangle", "square", "triangle", "hexagon", "L", "T", "hourglass")),
}


def build_task(task_class: str, index: int, kind: str, rng: np.random.Generator) -> GeneratedTask:
    """Task ``index`` of ``task_class`` with an object of ``kind``, drawn from ``rng``."""
    plane, builder, _ = CLASSES[task_class]
    parts, facts = builder(rng, make_shape(kind, rng))
    shape: Shape = parts["shape"]
    return GeneratedTask(
        name=f"{task_class}-{index:02d}-{kind.lower()}", task_class=task_class, plane=plane,
        shape=shape, boundary=tuple(parts["boundary"]),
        obstacles=tuple(parts.get("obstacles", ())), start=parts["start"],
        goal=parts["goal"], facts=tuple((k, round(float(v), 6)) for k, v in facts.items()))


def shape_cycle(task_class: str, rng: np.random.Generator, count: int) -> Sequence[str]:
    """``count`` object kinds for a class: its kinds in a random order, repeated."""
    kinds = CLASSES[task_class][2]
    order = [kinds[i] for i in rng.permutation(len(kinds))]
    return [order[k % len(order)] for k in range(count)]
