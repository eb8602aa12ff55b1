"""Scenario files: the six shipped scenarios, the format's defaults, and every kind of bad input."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shapely.geometry import box as _box

from tests.paths import BAD, SCENARIOS
from tests.scenes import BOX_TEXT, SQUARE_TEXT, square_in_box
from vimiqp.errors import ScenarioError
from vimiqp.geometry.collision import free_space, object_polygon, penetration_depth
from vimiqp.geometry.polygons import signed_area
from vimiqp.options import PlannerOptions
from vimiqp.scenario import Fingers, Friction, Pose, Scenario
from vimiqp.scenario.checks import parse_scenario
from vimiqp.scenario.reader import load_scenario

SHIPPED = {"block-pivot", "corridor", "peg", "t-unpeg", "unpeg", "unpeg-traversal"}

TINY = square_in_box("tiny", goal="[0.5, 0.1, 90]")


def shipped(name: str) -> Scenario:
    return load_scenario(SCENARIOS / f"{name}.yaml")


def bounds(scenario: Scenario, which: str) -> tuple[float, ...]:
    body = object_polygon(scenario.object, getattr(scenario, which))
    return tuple(round(b, 9) for b in body.bounds)


# --- the shipped scenarios ---


def test_all_six_scenarios_ship_and_load(scenario_paths):
    assert {p.stem for p in scenario_paths} >= SHIPPED
    for path in scenario_paths:
        scenario = load_scenario(path)
        assert scenario.source == str(path)
        assert scenario.description, f"{path.name} has no description"


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_start_and_goal_touch_but_do_not_penetrate(name):
    scenario = shipped(name)
    free = free_space(scenario.environment)
    for pose in (scenario.start, scenario.goal):
        assert penetration_depth(free, object_polygon(scenario.object, pose)) <= 1e-6


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_paper_settings(name):
    scenario = shipped(name)
    assert scenario.object.mass == 0.1
    assert scenario.friction.finger == scenario.friction.environment == 0.1
    assert (scenario.fingers.count, scenario.fingers.max_force) == (2, 10.0)
    assert scenario.planner.slices == 7
    assert scenario.planner.slice_range == pytest.approx((-math.pi / 2, math.pi / 2))
    assert scenario.planner.mccormick_segments == 12 and scenario.planner.dt == 0.1
    assert signed_area(scenario.object.vertices) > 0
    assert signed_area(scenario.environment.boundary) > 0


def test_block_pivot_square_inertia_and_radians():
    scenario = shipped("block-pivot")
    a, m = 0.4, 0.1
    assert scenario.object.inertia == pytest.approx(m * (a * a + a * a) / 12)
    assert scenario.goal.theta == pytest.approx(math.pi / 2)
    assert bounds(scenario, "start") == (-0.2, 0.0, 0.2, 0.4)  # resting on the floor


def test_corridor_rectangle_area_and_gap():
    scenario = shipped("corridor")
    assert signed_area(scenario.object.vertices) == pytest.approx(0.195 * 0.78)
    boundary = scenario.environment.boundary
    assert (0.0, 0.6) in boundary and (0.0, 0.4) in boundary  # the 0.2 m gap


def test_peg_goal_is_in_the_slot_turned_by_minus_90():
    scenario = shipped("peg")
    assert scenario.name == "peg-in-wall"
    assert scenario.goal.theta == pytest.approx(-math.pi / 2)
    assert bounds(scenario, "goal") == (0.35, 0.5, 0.95, 0.7)


def test_t_is_minus_s_with_bar_in_the_hole_then_standing_on_the_floor():
    scenario = shipped("t-unpeg")
    vertices = scenario.object.vertices
    assert len(vertices) == 8 and signed_area(vertices) > 0
    assert signed_area(vertices) == pytest.approx(0.64 * 0.16 + 0.16 * 0.48)
    assert (0.32, -0.16) in vertices and (0.08, 0.48) in vertices  # B = -S: bar at the bottom
    # start: bar upright in the hole, stem lying on the floor to the left
    start = object_polygon(scenario.object, scenario.start)
    expected = _box(-0.08, -0.24, 0.08, 0.40).union(_box(-0.56, 0.0, -0.08, 0.16))
    assert start.symmetric_difference(expected).area == pytest.approx(0.0, abs=1e-12)
    # goal: an inverted T, bar on the floor around x = 0.5, stem up
    goal = object_polygon(scenario.object, scenario.goal)
    expected = _box(0.18, 0.0, 0.82, 0.16).union(_box(0.42, 0.16, 0.58, 0.64))
    assert goal.symmetric_difference(expected).area == pytest.approx(0.0, abs=1e-12)


def test_unpeg_traversal_is_unpeg_seen_from_above():
    sagittal, traversal = shipped("unpeg"), shipped("unpeg-traversal")
    assert (sagittal.plane, traversal.plane) == ("sagittal", "traversal")
    assert sagittal.object == traversal.object and sagittal.environment == traversal.environment
    assert (sagittal.start, sagittal.goal) == (traversal.start, traversal.goal)
    assert traversal.friction.ground == 0.3 and traversal.gravity == (0.0, 0.0)
    assert bounds(sagittal, "start") == (-0.08, -0.5, 0.08, 0.1)  # on the bottom of the hole


# --- the format's defaults and conversions ---


def test_defaults_of_a_minimal_file():
    scenario = parse_scenario(TINY, "tiny.yaml")
    assert scenario.object.mass == 0.1 and scenario.environment.obstacles == ()
    assert scenario.friction == Friction() and scenario.fingers == Fingers()
    assert scenario.planner == PlannerOptions()
    assert scenario.description == "" and scenario.goal.theta == pytest.approx(math.pi / 2)


def test_clockwise_outline_is_stored_counter_clockwise():
    text = TINY.replace(SQUARE_TEXT,
                        "[[-0.1, 0.1], [0.1, 0.1], [0.1, -0.1], [-0.1, -0.1]]")
    scenario = parse_scenario(text, "cw.yaml")
    assert signed_area(scenario.object.vertices) > 0
    assert set(scenario.object.vertices) == {(-0.1, 0.1), (0.1, 0.1), (0.1, -0.1), (-0.1, -0.1)}


def test_planner_block_maps_to_options_in_radians():
    text = TINY + ("planner:\n  slices: 5\n  slice_range: [-45, 45]\n  dt: 5e-2\n"
                   "  max_samples: 3\n  mccormick_segments: 8\n  seed: 7\n  time_limit: 30\n")
    options = parse_scenario(text, "p.yaml").planner
    assert (options.slices, options.max_samples, options.mccormick_segments) == (5, 3, 8)
    assert options.slice_range == pytest.approx((-math.pi / 4, math.pi / 4))
    assert (options.dt, options.seed, options.time_limit) == (0.05, 7, 30.0)
    assert options.screen_knots  # on unless the file switches it off (issue #17)
    assert not parse_scenario(text + "  screen_knots: false\n", "p.yaml").planner.screen_knots
    assert options.envelope_encoding == "pieces"  # one binary per piece unless the file asks
    log = parse_scenario(text + "  envelope_encoding: log\n", "p.yaml").planner
    assert log.envelope_encoding == "log"
    assert (options.plan_cost, options.plan_cost_rounds) == (True, 0)  # issue #16
    whole = parse_scenario(text + "  plan_cost: false\n  plan_cost_rounds: 3\n", "p.yaml")
    assert (whole.planner.plan_cost, whole.planner.plan_cost_rounds) == (False, 3)
    assert options.plan_cost_bound_steps == 0  # no block bound unless asked for
    bounded = parse_scenario(text + "  plan_cost_bound_steps: 10\n", "p.yaml")
    assert bounded.planner.plan_cost_bound_steps == 10
    assert options.land_samples  # the landing tries too (issue #17)
    assert not parse_scenario(text + "  land_samples: false\n", "p.yaml").planner.land_samples
    assert not options.ground_samples  # measured off (issue #17)
    assert parse_scenario(text + "  ground_samples: true\n", "p.yaml").planner.ground_samples
    assert options.pivot_first  # a resting object's turn pivots first (issue #17)
    assert not parse_scenario(text + "  pivot_first: false\n", "p.yaml").planner.pivot_first
    assert options.table_rests  # on since session 26
    assert not parse_scenario(text + "  table_rests: false\n", "p.yaml").planner.table_rests
    assert options.envelope_refinements == 0  # measured off (session 10)
    refined = parse_scenario(text + "  envelope_refinements: 2\n", "p.yaml").planner
    assert refined.envelope_refinements == 2
    assert not options.whole_motion_retry  # measured off (issue #17)
    assert parse_scenario(text + "  whole_motion_retry: true\n",
                          "p.yaml").planner.whole_motion_retry


def test_obstacles_inside_the_boundary_are_kept_counter_clockwise():
    text = TINY.replace("  boundary:", "  obstacles:\n    - [[0.3, 0.5], [0.3, 0.7], [0.5, 0.7]]"
                        "\n  boundary:")
    (obstacle,) = parse_scenario(text, "o.yaml").environment.obstacles
    assert signed_area(obstacle) > 0


# --- bad input: one case per kind of violation ---

VERTS, BOUNDARY = SQUARE_TEXT, BOX_TEXT  # as square_in_box writes them
BAD_EDITS = [
    # (case, old text, new text, key in the message, words in the message)
    ("unknown top key", "goal:", "gaol: [0, 0, 0]\ngoal:", "gaol", "did you mean 'goal'"),
    ("unknown nested key", "  vertices", "  mas: 1\n  vertices", "object.mas",
     "did you mean 'mass'"),
    ("missing key", "plane: sagittal\n", "", "plane", "missing"),
    ("missing nested key", f"  vertices: {VERTS}\n", "  mass: 0.1\n", "object.vertices", "missing"),
    ("bad name", "name: tiny", "name: Tiny Box", "name", "[a-z0-9-]+"),
    ("name not a string", "name: tiny", "name: 12", "name", "string"),
    ("wrong format", "name: tiny", "format: vimiqp.scenario/2\nname: tiny", "format",
     "vimiqp.scenario/1"),
    ("unknown plane", "plane: sagittal", "plane: vertical", "plane", "sagittal, traversal"),
    ("block not a mapping", f"object:\n  vertices: {VERTS}\n", "object: [1, 2]\n", "object",
     "mapping"),
    ("bool is not a number", f"  vertices: {VERTS}", f"  vertices: {VERTS}\n  mass: true",
     "object.mass", "number (got true)"),
    ("nan", f"  vertices: {VERTS}", f"  vertices: {VERTS}\n  mass: .nan", "object.mass", "finite"),
    ("infinity", "goal: [0.5, 0.1, 90]", "goal: [.inf, 0.1, 90]", "goal", "finite"),
    ("non-positive mass", f"  vertices: {VERTS}", f"  vertices: {VERTS}\n  mass: 0",
     "object.mass", "positive"),
    ("pose of 2 numbers", "start: [0, 0.1, 0]", "start: [0, 0.1]", "start", "[x, y, theta]"),
    ("point of 1 number", VERTS, "[[-0.1, -0.1], [0.1], [0.1, 0.1], [-0.1, 0.1]]",
     "object.vertices[1]", "[x, y]"),
    ("self-intersecting outline", VERTS, "[[-0.1, -0.1], [0.1, 0.1], [0.1, -0.1], [-0.1, 0.1]]",
     "object.vertices", "not a simple polygon"),
    ("two distinct vertices", VERTS, "[[0, 0], [0.1, 0], [0, 0]]", "object.vertices",
     "3 distinct vertices"),
    ("zero area", VERTS, "[[0, 0], [0.1, 0], [0.2, 0]]", "object.vertices", "zero area"),
    ("closed outline", VERTS, VERTS[:-1] + ", [-0.1, -0.1]]", "object.vertices",
     "list each vertex once"),
    ("repeated vertex", VERTS, "[[-0.1, -0.1], [0.1, -0.1], [0.1, -0.1], [0.1, 0.1]]",
     "object.vertices", "twice"),
    ("self-intersecting boundary", BOUNDARY, "[[-1, 0], [1, 1], [1, 0], [-1, 1]]",
     "environment.boundary", "not a simple polygon"),
    ("obstacle not simple", "  boundary:", "  obstacles:\n    - [[0, 0.5], [0.2, 0.7], [0.2, 0.5],"
     " [0, 0.7]]\n  boundary:", "environment.obstacles[0]", "not a simple polygon"),
    ("obstacle outside", "  boundary:", "  obstacles: [[[0.9, 0.5], [1.5, 0.5], [1.5, 0.7]]]\n"
     "  boundary:", "environment.obstacles[0]", "not inside the boundary"),
    ("finger friction", "goal:", "friction: {finger: 2.5}\ngoal:", "friction.finger", "[0, 2]"),
    ("environment friction", "goal:", "friction: {environment: -0.1}\ngoal:",
     "friction.environment", "[0, 2]"),
    ("ground friction", "goal:", "friction: {ground: 3}\ngoal:", "friction.ground", "[0, 2]"),
    ("no fingers", "goal:", "fingers: {count: 0}\ngoal:", "fingers.count", "1 to 4"),
    ("five fingers", "goal:", "fingers: {count: 5}\ngoal:", "fingers.count", "1 to 4"),
    ("max_force", "goal:", "fingers: {max_force: 0}\ngoal:", "fingers.max_force", "positive"),
    ("unknown robot", "goal:", "fingers: {robot: yumo}\ngoal:", "fingers.robot",
     "did you mean 'yumi'"),
    ("robot with 3 fingers", "goal:", "fingers: {count: 3, robot: yumi}\ngoal:",
     "fingers.robot", "expected fingers.count 2 (got 3)"),
    ("robot_base without robot", "goal:", "fingers: {robot_base: [0, 0]}\ngoal:",
     "fingers.robot_base", "only meaningful with fingers.robot"),
    ("one workspace for two fingers", "goal:",
     "fingers: {workspace: [[[0, 0], [1, 0], [1, 1]]]}\ngoal:", "fingers.workspace",
     "list of 2 polygons"),
    ("workspace not simple", "goal:", "fingers: {count: 1, workspace: "
     "[[[0, 0], [1, 1], [1, 0], [0, 1]]]}\ngoal:", "fingers.workspace[0]",
     "not a simple polygon"),
    ("max_speed", "goal:", "fingers: {max_speed: 0}\ngoal:", "fingers.max_speed", "positive"),
    ("separation reversed", "goal:", "fingers: {separation: [0.5, 0.1]}\ngoal:",
     "fingers.separation", "0 <= min < max"),
    ("separation of one finger", "goal:", "fingers: {count: 1, separation: [0, 1]}\ngoal:",
     "fingers.separation", "at least 2 fingers"),
    ("order without axis", "goal:", "fingers: {order: {slack: 0.2}}\ngoal:",
     "fingers.order.axis", "missing"),
    ("order along zero", "goal:", "fingers: {order: {axis: [0, 0], slack: 0}}\ngoal:",
     "fingers.order.axis", "non-zero"),
    ("no slices", "goal:", "planner: {slices: 0}\ngoal:", "planner.slices", "at least 1"),
    ("fractional slices", "goal:", "planner: {slices: 2.5}\ngoal:", "planner.slices", "whole"),
    ("empty slice range", "goal:", "planner: {slice_range: [30, -30]}\ngoal:",
     "planner.slice_range", "lo < hi"),
    ("point slice range", "goal:", "planner: {slice_range: [0, 0]}\ngoal:",
     "planner.slice_range", "lo < hi"),
    ("dt", "goal:", "planner: {dt: 0}\ngoal:", "planner.dt", "positive"),
    ("max_samples", "goal:", "planner: {max_samples: 0}\ngoal:", "planner.max_samples",
     "at least 1"),
    ("mccormick", "goal:", "planner: {mccormick_segments: 0}\ngoal:",
     "planner.mccormick_segments", "at least 1"),
    ("envelope encoding", "goal:", "planner: {envelope_encoding: binary}\ngoal:",
     "planner.envelope_encoding", "expected one of pieces, log (got 'binary')"),
    ("time_limit", "goal:", "planner: {time_limit: -5}\ngoal:", "planner.time_limit", "positive"),
    ("negative seed", "goal:", "planner: {seed: -1}\ngoal:", "planner.seed", "at least 0"),
    ("screen not a flag", "goal:", "planner: {screen_knots: 1}\ngoal:", "planner.screen_knots",
     "true or false"),
    ("plan cost not a flag", "goal:", "planner: {plan_cost: yes please}\ngoal:",
     "planner.plan_cost", "true or false"),
    ("negative plan cost rounds", "goal:", "planner: {plan_cost_rounds: -1}\ngoal:",
     "planner.plan_cost_rounds", "at least 0"),
    ("too many envelope refinements", "goal:", "planner: {envelope_refinements: 101}\ngoal:",
     "planner.envelope_refinements", "expected a whole number from 0 to 100 (got 101)"),
    ("block bound steps a fraction", "goal:", "planner: {plan_cost_bound_steps: 2.5}\ngoal:",
     "planner.plan_cost_bound_steps", "expected a whole number (got 2.5)"),
    ("start penetrates", "start: [0, 0.1, 0]", "start: [0, 0.09, 0]", "start",
     "penetrates the environment by 0.01 m"),
    ("goal penetrates when turned", "goal: [0.5, 0.1, 90]", "goal: [0.5, 0.1, 45]", "goal",
     "penetrates the environment by 0.0414214 m"),
    ("goal outside", "goal: [0.5, 0.1, 90]", "goal: [5, 5, 0]", "goal", "outside the boundary"),
    ("duplicate key", "goal:", "name: again\ngoal:", "name", "twice"),
]


@pytest.mark.parametrize(("case", "old", "new", "key", "words"), BAD_EDITS,
                         ids=[edit[0] for edit in BAD_EDITS])
def test_bad_input_names_the_key(tmp_path, case, old, new, key, words):
    assert old in TINY, case
    path = tmp_path / "bad.yaml"
    path.write_text(TINY.replace(old, new, 1))
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert info.value.key == key
    assert str(info.value).startswith(f"{path}:")
    assert f": {key}: " in str(info.value) and words in str(info.value)


def test_error_points_at_the_yaml_line():
    text = TINY + "friction:\n  finger: 0.1\n  enviroment: 0.1\n"
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, "f.yaml")
    assert info.value.line == 11
    assert str(info.value) == ("f.yaml:11: friction.enviroment: unknown key "
                               "(did you mean 'environment'?) (got 'enviroment')")


def test_penetration_message_names_the_pose_and_depth():
    with pytest.raises(ScenarioError) as info:
        parse_scenario(TINY.replace("start: [0, 0.1, 0]", "start: [0, 0.05, 0]"), "f.yaml")
    assert str(info.value) == ("f.yaml:7: start: the object at this pose penetrates the "
                               "environment by 0.05 m (more than the 1e-06 m tolerance) "
                               "(got [0, 0.05, 0])")


def test_touching_within_the_tolerance_is_valid():
    parse_scenario(TINY.replace("start: [0, 0.1, 0]", "start: [0, 0.0999995, 0]"), "f.yaml")


BAD_FILES = {
    "bad-name": "name", "bool-mass": "object.mass", "empty": "<file>",
    "goal-outside": "goal", "missing-goal": "goal", "not-a-mapping": "<file>",
    "obstacle-outside": "environment.obstacles[0]", "self-intersecting": "object.vertices",
    "start-penetrates": "start", "syntax-error": "<yaml>", "typo-fricton": "fricton",
}


def test_every_bad_file_is_listed():
    assert {p.stem for p in BAD.glob("*.yaml")} == set(BAD_FILES)


@pytest.mark.parametrize(("stem", "key"), sorted(BAD_FILES.items()))
def test_bad_files(stem, key):
    with pytest.raises(ScenarioError) as info:
        load_scenario(BAD / f"{stem}.yaml")
    assert info.value.key == key


def test_unreadable_file(tmp_path):
    with pytest.raises(ScenarioError, match="<file>: cannot be read"):
        load_scenario(tmp_path / "nope.yaml")


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(position=st.integers(0, len(TINY) - 1), junk=st.sampled_from(
    ["", "x", "-", ":", "[", "]", "0", ".", "\n", " ", "#", "9e9", "!!", "&a", "*a", "{"]),
    width=st.integers(0, 3))
def test_any_corruption_gives_a_scenario_or_a_scenario_error(position, junk, width):
    text = TINY[:position] + junk + TINY[position + width:]
    try:
        parse_scenario(text, "fuzz.yaml")
    except ScenarioError as exc:
        assert str(exc).startswith("fuzz.yaml")


def test_a_pose_is_written_in_metres_and_degrees() -> None:
    """One formatter for every message that names a pose (the roadmap's, the proofs')."""
    assert Pose(0.5, -0.25, math.pi / 2).text() == "(0.5 m, -0.25 m, 90 deg)"
    assert Pose(1 / 3, 0.0, -math.radians(60)).text() == "(0.333333 m, 0 m, -60 deg)"
