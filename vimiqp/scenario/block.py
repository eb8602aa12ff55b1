"""One mapping of a scenario file, with its YAML lines: typed getters that fail with the
file, the line, the dotted key, what is wrong and the value found
(``FILE[:LINE]: KEY: what is wrong (got VALUE)``). Used by ``vimiqp.scenario.checks`` and
``vimiqp.scenario.limits_checks``.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Sequence
from typing import Any, NoReturn

import shapely
from shapely.geometry import Polygon

from vimiqp.errors import ScenarioError
from vimiqp.geometry.polygons import counter_clockwise
from vimiqp.scenario.model import Point, Pose
from vimiqp.scenario.yaml_lines import show as _show

MAX_COORDINATE = 1000.0  # metres: every vertex and pose position lies within +-1000 m
MAX_ANGLE = 3600.0  # degrees: every pose angle and slice_range end, ten turns either way
MAX_FLOAT = 1.7976931348623157e308
_MISSING = object()



class Block:
    """A mapping of the file at dotted ``path``: typed getters that fail with file and line."""

    def __init__(self, data: Any, path: str, source: str, line: int | None = None) -> None:
        self.data, self.path, self.source = data, path, source
        self.start = getattr(data, "line", line)

    def key(self, name: str) -> str:
        return f"{self.path}.{name}" if self.path and name else (self.path or name)

    def line(self, name: str) -> int | None:
        lines = getattr(self.data, "value_lines", {})
        return lines.get(name, getattr(self.data, "key_lines", {}).get(name, self.start))

    def fail(self, name: str, problem: str, got: Any = _MISSING, line: Any = _MISSING) -> NoReturn:
        """Raise the ScenarioError for key ``name``; ``line=None`` means no line is known."""
        shown = "" if got is _MISSING else f" (got {_show(got)})"
        where = self.line(name) if line is _MISSING else line
        raise ScenarioError(self.source, self.key(name) or "<file>", problem + shown, where)

    def has(self, name: str) -> bool:
        return name in self.data

    def get(self, name: str, default: Any = None) -> Any:
        return self.data.get(name, default)

    def check_keys(self, known: Sequence[str], required: Sequence[str]) -> None:
        for name, line in getattr(self.data, "duplicates", []):
            self.fail(str(name), "appears twice in the same block", line=line)
        for name in self.data:
            if name not in known:
                close = difflib.get_close_matches(str(name), known, n=1)
                hint = f"did you mean '{close[0]}'?" if close else f"known: {', '.join(known)}"
                self.fail(str(name), f"unknown key ({hint})", name,
                          line=getattr(self.data, "key_lines", {}).get(name, self.start))
        for name in required:
            if name not in self.data:
                self.fail(name, "required key is missing", line=self.start if self.path else None)

    def block(self, name: str, required: bool = False) -> Block:
        value = self.data.get(name)
        if value is None and not required:
            value = {}  # an absent or empty block takes every default
        if not isinstance(value, dict):
            self.fail(name, "expected a mapping of keys", value)
        return Block(value, self.key(name), self.source, self.line(name))

    def text(self, name: str, default: Any = _MISSING) -> str:
        value = self.data.get(name, default)
        if value is None and default is not _MISSING:
            return default  # an optional key left empty
        if not isinstance(value, str):
            self.fail(name, "expected a string", value)
        return value

    def choice(self, name: str, options: Sequence[str], default: Any = _MISSING) -> str:
        value = self.data.get(name, default)
        if value is None and default is not _MISSING:
            return str(default)  # an optional key left empty
        if value not in options:
            close = difflib.get_close_matches(str(value), options, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            self.fail(name, f"expected one of {', '.join(options)}{hint}", value)
        return value

    def number(self, name: str, default: float, *, positive: bool = False,
               lo: float | None = None, hi: float | None = None) -> float:
        value = self.data.get(name, default)
        if not _is_number(value):
            self.fail(name, "expected a finite number", value)
        bounds = "" if hi is None else f"{'(0' if lo is None else f'[{lo:g}'}, {hi:g}]"
        if positive and not value > 0:
            self.fail(name, f"expected a positive number{' in ' if bounds else ''}{bounds}",
                      value)
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            self.fail(name, f"expected a number in {bounds}", value)
        return float(value)

    def flag(self, name: str, default: bool) -> bool:
        value = self.data.get(name, default)
        if not isinstance(value, bool):
            self.fail(name, "expected true or false", value)
        return value

    def integer(self, name: str, default: int, *, lo: int, hi: int) -> int:
        value = self.data.get(name, default)
        if not isinstance(value, int) or isinstance(value, bool):
            self.fail(name, "expected a whole number", value)
        if value < lo:
            self.fail(name, f"expected a whole number at least {lo} (from {lo} to {hi})", value)
        if value > hi:
            self.fail(name, f"expected a whole number from {lo} to {hi}", value)
        return value

    def numbers(self, name: str, expected: str, count: int, default: Any = _MISSING,
                value: Any = _MISSING, line: Any = _MISSING,
                limit: float | tuple[float, ...] = MAX_COORDINATE) -> tuple[float, ...]:
        """``count`` finite numbers, the k-th within +-``limit`` (or +-``limit[k]``)."""
        value = self.data.get(name, default) if value is _MISSING else value
        if not isinstance(value, list | tuple) or len(value) != count:
            self.fail(name, f"expected {expected}", value, line)
        if not all(_is_number(v) for v in value):
            self.fail(name, f"expected {expected} of finite numbers", value, line)
        limits = limit if isinstance(limit, tuple) else (limit,) * count
        if any(abs(v) > bound for v, bound in zip(value, limits, strict=True)):
            within = ", ".join(f"+-{bound:g}" for bound in limits)
            self.fail(name, f"expected {expected} within [{within}]", value, line)
        return tuple(float(v) for v in value)

    def pose(self, name: str) -> Pose:
        x, y, theta = self.numbers(name, "[x, y, theta] (metres, metres, degrees)", 3,
                                   limit=(MAX_COORDINATE, MAX_COORDINATE, MAX_ANGLE))
        return Pose(x, y, math.radians(theta))

    def polygon(self, name: str, what: str, most: int, value: Any = _MISSING,
                line: Any = _MISSING) -> tuple[Point, ...]:
        value = self.data.get(name) if value is _MISSING else value
        line = self.line(name) if line is _MISSING else line
        if not isinstance(value, list) or not 3 <= len(value) <= most:
            self.fail(name, f"expected the {what} as a list of 3 to {most} [x, y] points",
                      value, line)
        points = [self.numbers(f"{name}[{k}]", "a point [x, y]", 2, value=v,
                               line=item_line(value, k, line))
                  for k, v in enumerate(value)]
        problem = _polygon_problem(points, what)
        if problem:
            self.fail(name, problem, value, line)
        return counter_clockwise([(x, y) for x, y in points])


def _polygon_problem(points: list[tuple[float, ...]], what: str) -> str | None:
    """Why the points are not a simple polygon with positive area, or None."""
    if len(set(points)) < 3:
        return f"the {what} needs at least 3 distinct vertices"
    if points[0] == points[-1]:
        return f"the {what} repeats its first vertex at the end; list each vertex once"
    if len(set(points)) < len(points):
        return f"the {what} lists a vertex twice"
    polygon = Polygon(points)
    if polygon.convex_hull.area <= 1e-12:  # all vertices on one line
        return f"the {what} has zero area"
    if not polygon.is_valid:
        return f"the {what} is not a simple polygon ({shapely.is_valid_reason(polygon)})"
    return None


def _is_number(value: Any) -> bool:
    """A finite float, or an int a float can hold (``math.isfinite`` overflows on 10**400)."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    return abs(value) <= MAX_FLOAT if isinstance(value, int) else math.isfinite(value)


def item_line(items: Any, k: int, fallback: int | None) -> int | None:
    lines = getattr(items, "item_lines", None)
    return lines[k] if lines and k < len(lines) else fallback


