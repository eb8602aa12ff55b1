"""Validation of scenario files: YAML text to a `Scenario`, or one `ScenarioError`.

Implements docs/scenario-format.md (`vimiqp.scenario/1`) exactly: unknown keys are
errors, defaults are the documented ones, angles are degrees in the file and radians
in the dataclasses, polygons are stored counter-clockwise. Every error names the file,
the YAML line where it is known, the dotted key, what is wrong and the value found:
``FILE[:LINE]: KEY: what is wrong (got VALUE)``.
"""

from __future__ import annotations

import math
import re
from typing import Any

from shapely.geometry import Polygon

from vimiqp.errors import GeometryError, ScenarioError
from vimiqp.geometry.collision import free_space, object_polygon, penetration_depth
from vimiqp.options import (
    ENVELOPE_ENCODINGS,
    MAX_DT,
    MAX_MCCORMICK_SEGMENTS,
    MAX_PLAN_COST_ROUNDS,
    MAX_SAMPLES,
    MAX_SEED,
    MAX_SLICES,
    MAX_TIME_LIMIT,
    WHOLE_RANGES,
    PlannerOptions,
)
from vimiqp.scenario.block import MAX_ANGLE, Block, item_line
from vimiqp.scenario.limits_checks import LIMIT_KEYS, finger_limits
from vimiqp.scenario.model import (
    FORMAT,
    Environment,
    Fingers,
    Friction,
    ObjectShape,
    Pose,
    Scenario,
)
from vimiqp.scenario.yaml_lines import load_mapping

__all__ = ["parse_scenario"]

NAME_PATTERN = re.compile(r"[a-z0-9-]+")
PLANES = ("sagittal", "traversal")
FRICTION_MAX = 2.0  # finger, environment and ground coefficients are accepted in [0, 2]
MAX_FINGERS = 4
# Limits beyond which no scenario is meaningful (docs/scenario-format.md, "Limits"): they
# keep every later computation finite, small and fast, whatever the file says.
MAX_NAME_LENGTH = 64  # characters: the name is a folder name
MASS_RANGE = (1e-3, 1e3)  # kilograms
MAX_FINGER_FORCE = 1e4  # newtons
MAX_OBJECT_VERTICES = 64
MAX_POLYGON_VERTICES = 1000  # boundary and each obstacle
MAX_OBSTACLES = 100

TOP_KEYS = ("format", "name", "description", "plane", "object", "environment", "start",
            "goal", "friction", "fingers", "planner")
TOP_REQUIRED = ("name", "plane", "object", "environment", "start", "goal")
OBJECT_KEYS = ("vertices", "mass")
ENVIRONMENT_KEYS = ("boundary", "obstacles")
FRICTION_KEYS = ("finger", "environment", "ground", "ground_support")
GROUND_SUPPORTS = ("area", "vertices")
FINGER_KEYS = ("count", "max_force", *LIMIT_KEYS)
PLANNER_KEYS = ("slices", "slice_range", "dt", "max_samples", "mccormick_segments",
                "envelope_encoding", "seed",
                "time_limit", "screen_knots", "plan_cost", "plan_cost_rounds",
                "plan_cost_bound_steps", "land_samples", "ground_samples", "pivot_first",
                "goal_first", "whole_motion_retry", "edge_rejections",
                "edge_resamples", "resample_deterministic", "arrival_regrasps",
                "exact_boundary_torque", "envelope_refinements", "table_rests")


def parse_scenario(text: str, source: str) -> Scenario:
    """Validate the YAML text of a scenario file; ``source`` names it in error messages."""
    top = Block(_load(text, source), "", source)
    top.check_keys(TOP_KEYS, TOP_REQUIRED)
    if top.has("format") and top.get("format") != FORMAT:
        top.fail("format", f"expected '{FORMAT}'", top.get("format"))
    defaults = PlannerOptions()
    name = _name(top)
    plane = top.choice("plane", PLANES)
    shape = _object(top.block("object", required=True))
    environment = _environment(top.block("environment", required=True))
    start, goal = top.pose("start"), top.pose("goal")
    scenario = Scenario(
        name=name,
        plane=plane,  # type: ignore[arg-type]
        object=shape,
        environment=environment,
        start=start,
        goal=goal,
        friction=_friction(top.block("friction")),
        fingers=_fingers(top.block("fingers"), start, goal),
        planner=_planner(top.block("planner"), defaults),
        description=top.text("description", "").strip(),
        source=source,
    )
    for key in ("start", "goal"):
        _check_pose_is_free(scenario, key, top, defaults.touch_tolerance)
    return scenario


# --- the blocks of the file ---


def _name(top: Block) -> str:
    name = top.text("name")
    if not NAME_PATTERN.fullmatch(name):
        top.fail("name", "expected lower-case letters, digits and '-' only ([a-z0-9-]+)", name)
    if len(name) > MAX_NAME_LENGTH:
        top.fail("name", f"expected at most {MAX_NAME_LENGTH} characters (got {len(name)})")
    return name


def _object(block: Block) -> ObjectShape:
    block.check_keys(OBJECT_KEYS, ("vertices",))
    return ObjectShape(vertices=block.polygon("vertices", "object outline", MAX_OBJECT_VERTICES),
                       mass=block.number("mass", 0.1, positive=True, lo=MASS_RANGE[0],
                                         hi=MASS_RANGE[1]))


def _environment(block: Block) -> Environment:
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
                                 line=item_line(items, k, block.line("obstacles")))
        if not inside.covers(Polygon(obstacle)):
            block.fail(f"obstacles[{k}]", "the obstacle is not inside the boundary", items[k],
                       line=item_line(items, k, block.line("obstacles")))
        obstacles.append(obstacle)
    environment = Environment(boundary=boundary, obstacles=tuple(obstacles))
    try:
        free_space(environment)
    except GeometryError as exc:
        block.fail("obstacles", str(exc))
    return environment


def _friction(block: Block) -> Friction:
    block.check_keys(FRICTION_KEYS, ())
    return Friction(finger=block.number("finger", 0.1, lo=0.0, hi=FRICTION_MAX),
                    environment=block.number("environment", 0.1, lo=0.0, hi=FRICTION_MAX),
                    ground=block.number("ground", 0.3, lo=0.0, hi=FRICTION_MAX),
                    ground_support=block.choice("ground_support", GROUND_SUPPORTS)
                    if block.has("ground_support") else "area")


def _fingers(block: Block, start: Pose, goal: Pose) -> Fingers:
    block.check_keys(FINGER_KEYS, ())
    count = block.integer("count", 2, lo=1, hi=MAX_FINGERS)
    return Fingers(count=count,
                   max_force=block.number("max_force", 10.0, positive=True,
                                          hi=MAX_FINGER_FORCE),
                   limits=finger_limits(block, count, start, goal))


def _planner(block: Block, defaults: PlannerOptions) -> PlannerOptions:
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
        envelope_encoding=block.choice("envelope_encoding", ENVELOPE_ENCODINGS,
                                       defaults.envelope_encoding),
        seed=block.integer("seed", defaults.seed, lo=0, hi=MAX_SEED),
        time_limit=block.number("time_limit", defaults.time_limit, positive=True,
                                hi=MAX_TIME_LIMIT),
        screen_knots=block.flag("screen_knots", defaults.screen_knots),
        plan_cost=block.flag("plan_cost", defaults.plan_cost),
        plan_cost_rounds=block.integer("plan_cost_rounds", defaults.plan_cost_rounds, lo=0,
                                       hi=MAX_PLAN_COST_ROUNDS),
        plan_cost_bound_steps=block.integer("plan_cost_bound_steps",
                                            defaults.plan_cost_bound_steps, lo=0, hi=1000),
        land_samples=block.flag("land_samples", defaults.land_samples),
        ground_samples=block.flag("ground_samples", defaults.ground_samples),
        pivot_first=block.flag("pivot_first", defaults.pivot_first),
        goal_first=block.flag("goal_first", defaults.goal_first),
        whole_motion_retry=block.flag("whole_motion_retry", defaults.whole_motion_retry),
        edge_rejections=block.integer("edge_rejections", defaults.edge_rejections, lo=0,
                                      hi=MAX_SAMPLES),
        edge_resamples=block.integer("edge_resamples", defaults.edge_resamples, lo=0,
                                     hi=MAX_SAMPLES),
        resample_deterministic=block.flag("resample_deterministic",
                                          defaults.resample_deterministic),
        arrival_regrasps=block.integer("arrival_regrasps", defaults.arrival_regrasps, lo=0,
                                       hi=MAX_SAMPLES),
        exact_boundary_torque=block.flag("exact_boundary_torque",
                                         defaults.exact_boundary_torque),
        envelope_refinements=block.integer("envelope_refinements",
                                           defaults.envelope_refinements, lo=0,
                                           hi=WHOLE_RANGES["envelope_refinements"][1]),
        table_rests=block.flag("table_rests", defaults.table_rests),
    )
    try:
        return defaults.with_overrides(**values)
    except ValueError as exc:  # the checks above should have caught it first
        block.fail("", str(exc))


def _check_pose_is_free(scenario: Scenario, key: str, top: Block, tolerance: float) -> None:
    pose: Pose = getattr(scenario, key)
    body = object_polygon(scenario.object, pose)
    if not body.intersects(Polygon(scenario.environment.boundary)):
        top.fail(key, "the object at this pose lies outside the boundary", top.get(key))
    depth = penetration_depth(free_space(scenario.environment), body)
    if depth > tolerance:
        top.fail(key, f"the object at this pose penetrates the environment by {depth:.6g} m "
                 f"(more than the {tolerance:g} m tolerance)", top.get(key))


# --- the YAML text ---


def _load(text: str, source: str) -> dict[Any, Any]:
    """Parse the YAML; the top level must be a non-empty mapping."""
    expected = f"a mapping of scenario keys ({', '.join(TOP_REQUIRED)}, ...)"
    data = load_mapping(text, source, expected)
    if data is None:
        raise ScenarioError(source, "<file>", "is empty (expected a scenario mapping)")
    return data
