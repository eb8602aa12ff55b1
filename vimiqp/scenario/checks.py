"""Validation of scenario files: YAML text to a `Scenario`, or one `ScenarioError`.

Implements docs/scenario-format.md (`vimiqp.scenario/1`) exactly: unknown keys are
errors, defaults are the documented ones, angles are degrees in the file and radians
in the dataclasses, polygons are stored counter-clockwise. Every error names the file,
the YAML line where it is known, the dotted key, what is wrong and the value found:
``FILE[:LINE]: KEY: what is wrong (got VALUE)``.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Sequence
from typing import Any, NoReturn

import shapely
from shapely.geometry import Polygon

from vimiqp.errors import GeometryError, ScenarioError
from vimiqp.geometry.collision import free_space, object_polygon, penetration_depth
from vimiqp.geometry.polygons import counter_clockwise
from vimiqp.options import (
    MAX_DT,
    MAX_MCCORMICK_SEGMENTS,
    MAX_SAMPLES,
    MAX_SEED,
    MAX_SLICES,
    MAX_TIME_LIMIT,
    PlannerOptions,
)
from vimiqp.scenario.model import (
    FORMAT,
    Environment,
    Fingers,
    Friction,
    ObjectShape,
    Point,
    Pose,
    Scenario,
)
from vimiqp.scenario.yaml_lines import load_mapping
from vimiqp.scenario.yaml_lines import show as _show

__all__ = ["parse_scenario"]

NAME_PATTERN = re.compile(r"[a-z0-9-]+")
PLANES = ("sagittal", "traversal")
FRICTION_MAX = 2.0  # finger, environment and ground coefficients are accepted in [0, 2]
MAX_FINGERS = 4
# Limits beyond which no scenario is meaningful (docs/scenario-format.md, "Limits"): they
# keep every later computation finite, small and fast, whatever the file says.
MAX_NAME_LENGTH = 64  # characters: the name is a folder name
MAX_COORDINATE = 1000.0  # metres: every vertex and pose position lies within +-1000 m
MAX_ANGLE = 3600.0  # degrees: every pose angle and slice_range end, ten turns either way
MASS_RANGE = (1e-3, 1e3)  # kilograms
MAX_FINGER_FORCE = 1e4  # newtons
MAX_OBJECT_VERTICES = 64
MAX_POLYGON_VERTICES = 1000  # boundary and each obstacle
MAX_OBSTACLES = 100
MAX_FLOAT = 1.7976931348623157e308
_MISSING = object()

TOP_KEYS = ("format", "name", "description", "plane", "object", "environment", "start",
            "goal", "friction", "fingers", "planner")
TOP_REQUIRED = ("name", "plane", "object", "environment", "start", "goal")
OBJECT_KEYS = ("vertices", "mass")
ENVIRONMENT_KEYS = ("boundary", "obstacles")
FRICTION_KEYS = ("finger", "environment", "ground", "ground_support")
GROUND_SUPPORTS = ("area", "vertices")
FINGER_KEYS = ("count", "max_force")
PLANNER_KEYS = ("slices", "slice_range", "dt", "max_samples", "mccormick_segments", "seed",
                "time_limit")


def parse_scenario(text: str, source: str) -> Scenario:
    """Validate the YAML text of a scenario file; ``source`` names it in error messages."""
    top = _Block(_load(text, source), "", source)
    top.check_keys(TOP_KEYS, TOP_REQUIRED)
    if top.has("format") and top.get("format") != FORMAT:
        top.fail("format", f"expected '{FORMAT}'", top.get("format"))
    defaults = PlannerOptions()
    scenario = Scenario(
        name=_name(top),
        plane=top.choice("plane", PLANES),  # type: ignore[arg-type]
        object=_object(top.block("object", required=True)),
        environment=_environment(top.block("environment", required=True)),
        start=top.pose("start"),
        goal=top.pose("goal"),
        friction=_friction(top.block("friction")),
        fingers=_fingers(top.block("fingers")),
        planner=_planner(top.block("planner"), defaults),
        description=top.text("description", "").strip(),
        source=source,
    )
    for key in ("start", "goal"):
        _check_pose_is_free(scenario, key, top, defaults.touch_tolerance)
    return scenario


# --- the blocks of the file ---


def _name(top: _Block) -> str:
    name = top.text("name")
    if not NAME_PATTERN.fullmatch(name):
        top.fail("name", "expected lower-case letters, digits and '-' only ([a-z0-9-]+)", name)
    if len(name) > MAX_NAME_LENGTH:
        top.fail("name", f"expected at most {MAX_NAME_LENGTH} characters (got {len(name)})")
    return name


def _object(block: _Block) -> ObjectShape:
    block.check_keys(OBJECT_KEYS, ("vertices",))
    return ObjectShape(vertices=block.polygon("vertices", "object outline", MAX_OBJECT_VERTICES),
                       mass=block.number("mass", 0.1, positive=True, lo=MASS_RANGE[0],
                                         hi=MASS_RANGE[1]))


def _environment(block: _Block) -> Environment:
    block.check_keys(ENVIRONMENT_KEYS, ("boundary",))
    boundary = block.polygon("boundary", "boundary", MAX_POLYGON_VERTICES)
    obstacles = []
    items = block.get("obstacles", [])
    if items is None:
        items = []
    if not isinstance(items, list) or len(items) > MAX_OBSTACLES:
        block.fail("obstacles", f"expected a list of at most {MAX_OBSTACLES} polygons", items)
    inside = Polygon(boundary)
    for k in range(len(items)):
        obstacle = block.polygon(f"obstacles[{k}]", "obstacle", MAX_POLYGON_VERTICES,
                                 value=items[k],
                                 line=_item_line(items, k, block.line("obstacles")))
        if not inside.covers(Polygon(obstacle)):
            block.fail(f"obstacles[{k}]", "the obstacle is not inside the boundary", items[k],
                       line=_item_line(items, k, block.line("obstacles")))
        obstacles.append(obstacle)
    environment = Environment(boundary=boundary, obstacles=tuple(obstacles))
    try:
        free_space(environment)
    except GeometryError as exc:
        block.fail("obstacles", str(exc))
    return environment


def _friction(block: _Block) -> Friction:
    block.check_keys(FRICTION_KEYS, ())
    return Friction(finger=block.number("finger", 0.1, lo=0.0, hi=FRICTION_MAX),
                    environment=block.number("environment", 0.1, lo=0.0, hi=FRICTION_MAX),
                    ground=block.number("ground", 0.3, lo=0.0, hi=FRICTION_MAX),
                    ground_support=block.choice("ground_support", GROUND_SUPPORTS)
                    if block.has("ground_support") else "area")


def _fingers(block: _Block) -> Fingers:
    block.check_keys(FINGER_KEYS, ())
    return Fingers(count=block.integer("count", 2, lo=1, hi=MAX_FINGERS),
                   max_force=block.number("max_force", 10.0, positive=True,
                                          hi=MAX_FINGER_FORCE))


def _planner(block: _Block, defaults: PlannerOptions) -> PlannerOptions:
    block.check_keys(PLANNER_KEYS, ())
    slices = block.integer("slices", defaults.slices, lo=1, hi=MAX_SLICES)
    lo, hi = block.numbers("slice_range", "[lo, hi] in degrees", 2,
                           tuple(map(math.degrees, defaults.slice_range)), limit=MAX_ANGLE)
    if lo > hi or (lo == hi and slices > 1):
        block.fail("slice_range", f"expected [lo, hi] with lo < hi for {slices} slices "
                   "(lo == hi only with slices: 1)", block.get("slice_range"))
    values = dict(
        slices=slices,
        slice_range=(math.radians(lo), math.radians(hi)),
        dt=block.number("dt", defaults.dt, positive=True, hi=MAX_DT),
        max_samples=block.integer("max_samples", defaults.max_samples, lo=1, hi=MAX_SAMPLES),
        mccormick_segments=block.integer("mccormick_segments", defaults.mccormick_segments,
                                         lo=1, hi=MAX_MCCORMICK_SEGMENTS),
        seed=block.integer("seed", defaults.seed, lo=0, hi=MAX_SEED),
        time_limit=block.number("time_limit", defaults.time_limit, positive=True,
                                hi=MAX_TIME_LIMIT),
    )
    try:
        return defaults.with_overrides(**values)
    except ValueError as exc:  # the checks above should have caught it first
        block.fail("", str(exc))


def _check_pose_is_free(scenario: Scenario, key: str, top: _Block, tolerance: float) -> None:
    pose: Pose = getattr(scenario, key)
    body = object_polygon(scenario.object, pose)
    if not body.intersects(Polygon(scenario.environment.boundary)):
        top.fail(key, "the object at this pose lies outside the boundary", top.get(key))
    depth = penetration_depth(free_space(scenario.environment), body)
    if depth > tolerance:
        top.fail(key, f"the object at this pose penetrates the environment by {depth:.6g} m "
                 f"(more than the {tolerance:g} m tolerance)", top.get(key))


# --- one mapping of the file, with its YAML lines ---


class _Block:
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

    def block(self, name: str, required: bool = False) -> _Block:
        value = self.data.get(name)
        if value is None and not required:
            value = {}  # an absent or empty block takes every default
        if not isinstance(value, dict):
            self.fail(name, "expected a mapping of keys", value)
        return _Block(value, self.key(name), self.source, self.line(name))

    def text(self, name: str, default: Any = _MISSING) -> str:
        value = self.data.get(name, default)
        if value is None and default is not _MISSING:
            return default  # an optional key left empty
        if not isinstance(value, str):
            self.fail(name, "expected a string", value)
        return value

    def choice(self, name: str, options: Sequence[str]) -> str:
        value = self.data.get(name)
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
                               line=_item_line(value, k, line))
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


def _item_line(items: Any, k: int, fallback: int | None) -> int | None:
    lines = getattr(items, "item_lines", None)
    return lines[k] if lines and k < len(lines) else fallback


# --- the YAML text ---


def _load(text: str, source: str) -> dict[Any, Any]:
    """Parse the YAML; the top level must be a non-empty mapping."""
    expected = f"a mapping of scenario keys ({', '.join(TOP_REQUIRED)}, ...)"
    data = load_mapping(text, source, expected)
    if data is None:
        raise ScenarioError(source, "<file>", "is empty (expected a scenario mapping)")
    return data
