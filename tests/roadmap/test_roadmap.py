"""The roadmap and its values: hand-computed graphs, geometric cases, the paper's scenarios."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from shapely.geometry import Point, box

from tests.paths import SCENARIOS
from tests.scenes import SQUARE, SQUARE_TEXT
from vimiqp.errors import GeometryError
from vimiqp.options import PlannerOptions
from vimiqp.roadmap import (
    Region,
    Roadmap,
    Slice,
    best_region_path,
    build_roadmap,
    edge_value,
    region_distance,
    successors_by_value,
    value_iteration,
)
from vimiqp.scenario import Environment, ObjectShape, Pose, Scenario
from vimiqp.scenario.reader import load_scenario

PAPER = ("block-pivot", "corridor", "peg", "t-unpeg", "unpeg", "unpeg-traversal")
CORRIDOR_RECT = ((-0.0975, -0.39), (0.0975, -0.39), (0.0975, 0.39), (-0.0975, 0.39))
CORRIDOR = ((1, 0), (1, 1), (0.25, 1), (0, 0.6), (-0.25, 1), (-1, 1), (-1, 0), (-0.25, 0),
            (0, 0.4), (0.25, 0))


def _roadmap(sc: Scenario) -> Roadmap:
    """The roadmap with the scenario's own planner options."""
    return build_roadmap(sc, sc.planner)


def scenario(vertices, boundary, start, goal, obstacles=(), slices=7) -> Scenario:
    env = Environment(tuple(map(tuple, boundary)), tuple(obstacles))
    return Scenario("t", "sagittal", ObjectShape(tuple(vertices)), env, Pose(*start),
                    Pose(*goal), planner=PlannerOptions(slices=slices))


def tiny_region(index: int, centre: tuple[float, float], slice_index=0, theta=0.0) -> Region:
    x, y = centre
    return Region(index, slice_index, theta, box(x - 0.1, y - 0.1, x + 0.1, y + 0.1), centre)


def hand_made_roadmap() -> Roadmap:
    # A(0,0) B(3,0) C(0,4) D(3,4) in slice 0, E isolated, F above D in slice 1 (0.5 rad).
    regions = (tiny_region(0, (0, 0)), tiny_region(1, (3, 0)), tiny_region(2, (0, 4)),
               tiny_region(3, (3, 4)), tiny_region(4, (9, 9)), tiny_region(5, (3, 4), 1, 0.5))
    edges = ((0, 1), (0, 2), (0, 3), (1, 3), (2, 3), (3, 5))
    neighbours = ((1, 2, 3), (0, 3), (0, 3), (0, 1, 2, 5), (), (3,))
    slices = (Slice(0, 0.0, box(-1, -1, 10, 10), (0, 1, 2, 3, 4)),
              Slice(1, 0.5, box(2, 3, 4, 5), (5,)))
    return Roadmap(slices, regions, edges, neighbours, start_region=0, goal_region=3,
                   rotation_scale=2.0)


def test_value_iteration_on_a_hand_made_graph():
    roadmap = hand_made_roadmap()
    values = value_iteration(roadmap)
    # V(D)=0, V(B)=4, V(C)=3, V(A)=min(3+4, 4+3, 5)=5, V(E)=inf, V(F)=2.0*0.5=1
    assert values.node_value.tolist() == [5.0, 4.0, 3.0, 0.0, math.inf, 1.0]
    assert values.reachable and values.message == ""
    assert values.iterations == 2  # every node is one edge from D: one sweep, one to confirm
    assert edge_value(roadmap, values, 0, 1) == 7.0
    assert successors_by_value(roadmap, values, 0) == (3, 1, 2)  # B, C tie at 7: by index
    assert successors_by_value(roadmap, values, 0, frozenset({3})) == (1, 2)
    assert best_region_path(roadmap, values) == (0, 3)


def test_distance_counts_rotation_as_arc_length():
    a, b = tiny_region(0, (0, 0)), tiny_region(1, (3, 4), 1, math.pi / 2)
    assert region_distance(a, b, 0.5) == pytest.approx(5.0 + 0.5 * math.pi / 2)


def test_square_in_an_empty_box_has_one_region_per_slice():
    boundary = ((0, 0), (1, 0), (1, 0.5), (0, 0.5))
    roadmap = _roadmap(scenario(SQUARE, boundary, (0.2, 0.1, 0), (0.8, 0.1, math.pi / 2)))
    assert [len(s.regions) for s in roadmap.slices] == [1] * 7
    assert roadmap.edges == tuple((k, k + 1) for k in range(6))  # a chain of slices
    values = value_iteration(roadmap)
    assert roadmap.start_region == 3 and roadmap.goal_region == 6
    assert best_region_path(roadmap, values) == (3, 4, 5, 6)
    # all slice regions share the centre (0.5, 0.25): the value is pure rotation
    scale = roadmap.rotation_scale
    assert scale == pytest.approx(0.2 / math.sqrt(6))  # square: side / sqrt(6)
    assert values.node_value[3] == pytest.approx(scale * math.pi / 2, abs=1e-9)


def test_regions_are_convex_inside_cfree_and_cover_it():
    ell = ((0.0, 0.0), (0.3, 0.0), (0.3, 0.1), (0.1, 0.1), (0.1, 0.3), (0.0, 0.3))
    boundary = ((0, 0), (2, 0), (2, 1), (0, 1))
    obstacle = ((0.8, 0.3), (1.2, 0.3), (1.2, 0.5), (0.8, 0.5))
    roadmap = _roadmap(scenario(ell, boundary, (0.2, 0.0, 0), (1.5, 0.0, 0), [obstacle]))
    for s in roadmap.slices:
        pieces = [roadmap.regions[i].polygon for i in s.regions]
        assert sum(p.area for p in pieces) == pytest.approx(s.free.area, rel=1e-9)
        for p in pieces:
            assert p.convex_hull.area - p.area <= 1e-12
            assert s.free.buffer(1e-9).covers(p)
    for i, j in roadmap.edges:
        a, b = roadmap.regions[i], roadmap.regions[j]
        assert i < j and abs(a.slice_index - b.slice_index) <= 1
        if a.slice_index == b.slice_index:
            assert a.polygon.intersection(b.polygon).length > 1e-9
        else:
            assert a.polygon.intersection(b.polygon).area > 1e-12


def test_corridor_rectangle_must_lie_down_to_pass():
    sc = scenario(CORRIDOR_RECT, CORRIDOR, (-0.5, 0.5, 0), (0.5, 0.5, 0))
    roadmap = _roadmap(sc)
    values = value_iteration(roadmap)
    upright = roadmap.slices[3]
    assert upright.theta == 0.0 and upright.free.geom_type == "MultiPolygon"  # two rooms
    path = best_region_path(roadmap, values)
    assert path[0] == roadmap.start_region and path[-1] == roadmap.goal_region
    thetas = [roadmap.regions[i].theta for i in path]
    assert max(abs(t) for t in thetas) >= math.radians(60) - 1e-12
    for a, b in zip(path, path[1:], strict=False):
        assert b in roadmap.neighbours[a]
        assert values.node_value[b] < values.node_value[a]


def test_wall_splitting_the_box_is_unreachable_with_a_message():
    boundary = ((0, 0), (2, 0), (2, 1), (0, 1))
    wall = ((0.95, 0.0), (1.05, 0.0), (1.05, 1.0), (0.95, 1.0))
    roadmap = _roadmap(scenario(SQUARE, boundary, (0.5, 0.1, 0), (1.5, 0.1, 0), [wall]))
    values = value_iteration(roadmap)
    assert not values.reachable
    assert math.isinf(values.node_value[roadmap.start_region])
    assert not np.isnan(values.node_value).any()
    assert best_region_path(roadmap, values) == ()
    assert "-90, -60, -30, 0, 30, 60, 90 deg" in values.message
    assert "no sequence of slices connects them" in values.message


def test_goal_at_minus_60_degrees_is_located_in_its_slice():
    boundary = ((0, 0), (1, 0), (1, 0.5), (0, 0.5))
    roadmap = _roadmap(scenario(SQUARE, boundary, (0.2, 0.2, 0),
                                     (0.8, 0.2, math.radians(-60))))
    assert len(roadmap.slices) == 7
    assert roadmap.regions[roadmap.goal_region].theta == math.radians(-60)


def test_pose_in_the_wall_is_a_geometry_error_naming_pose_and_slice():
    boundary = ((0, 0), (1, 0), (1, 0.5), (0, 0.5))
    with pytest.raises(GeometryError, match=r"start pose \(0\.5 m, 0\.05 m, 0 deg\).*0 deg"):
        _roadmap(scenario(SQUARE, boundary, (0.5, 0.05, 0), (0.5, 0.1, 0)))


def test_start_region_is_located_with_the_largest_margin():
    boundary = ((0, 0), (2, 0), (2, 1), (0, 1))
    obstacle = ((0.8, 0.3), (1.2, 0.3), (1.2, 0.5), (0.8, 0.5))
    touching_ceiling = 1.0 - 0.1 * (math.cos(0.3) + math.sin(0.3))
    sc = scenario(SQUARE, boundary, (0.1, 0.1, 0), (1.0, touching_ceiling, 0.3), [obstacle])
    roadmap = _roadmap(sc)
    start = roadmap.regions[roadmap.start_region]
    goal = roadmap.regions[roadmap.goal_region]
    assert start.theta == 0.0 and goal.theta == 0.3  # the goal got its own slice
    assert start.polygon.distance(Point(0.1, 0.1)) <= 1e-6  # corner pose: touching
    assert goal.polygon.distance(Point(1.0, touching_ceiling)) <= 1e-6


def test_pose_near_a_shared_edge_goes_to_the_region_holding_it_deepest():
    boundary = ((0, 0), (2, 0), (2, 1), (0, 1))
    obstacle = ((0.8, 0.3), (1.2, 0.3), (1.2, 0.5), (0.8, 0.5))
    base = _roadmap(scenario(SQUARE, boundary, (0.1, 0.1, 0), (1.9, 0.9, 0), [obstacle]))
    i, j = next((a, b) for a, b in base.edges
                if base.regions[a].theta == 0.0 and base.regions[b].theta == 0.0)
    shared = base.regions[i].polygon.intersection(base.regions[j].polygon)
    mid = shared.interpolate(0.5, normalized=True)
    inside_j = base.regions[j].polygon.centroid
    step = np.array([inside_j.x - mid.x, inside_j.y - mid.y])
    x, y = np.array([mid.x, mid.y]) + 1e-7 * step / np.linalg.norm(step)  # 1e-7 m into j
    roadmap = _roadmap(scenario(SQUARE, boundary, (x, y, 0), (1.9, 0.9, 0), [obstacle]))
    assert base.regions[i].polygon.distance(Point(x, y)) <= 1e-6  # i holds it within tolerance
    assert roadmap.start_region == j  # but j holds it with the larger margin


@pytest.mark.parametrize("name", PAPER)
def test_paper_scenarios_connect_start_and_goal(name):
    path = SCENARIOS / f"{name}.yaml"
    if not path.exists():
        pytest.skip(f"{path.name} not written yet")
    roadmap = _roadmap(load_scenario(path))
    values = value_iteration(roadmap)
    assert values.reachable, values.message
    region_path = best_region_path(roadmap, values)
    assert region_path[0] == roadmap.start_region and region_path[-1] == roadmap.goal_region
    assert np.all(np.diff(values.node_value[list(region_path)]) < 0)


SPLIT_BOX = f"""\
name: split-box
plane: sagittal
object:
  vertices: {SQUARE_TEXT}
environment:
  boundary: [[0, 0], [2, 0], [2, 1], [0, 1]]
  obstacles: [[[0.95, 0], [1.05, 0], [1.05, 1], [0.95, 1]]]
start: [0.5, 0.1, 0]
goal: [1.5, 0.1, 0]
"""


@pytest.mark.slow
def test_cli_reports_the_best_path_and_draws_it(tmp_path):
    from click.testing import CliRunner

    from vimiqp.cli.roadmap import roadmap

    sc = tmp_path / "open.yaml"
    sc.write_text(SPLIT_BOX.replace("split-box", "open-box").replace(
        "  obstacles: [[[0.95, 0], [1.05, 0], [1.05, 1], [0.95, 1]]]\n", "").replace(
        "goal: [1.5, 0.1, 0]", "goal: [1.5, 0.1, 90]"))
    result = CliRunner().invoke(roadmap, [str(sc), "--json", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.output)
    assert summary["reachable"] and summary["slices"] == 7
    # one region per slice, all with one centre: turn 0 -> 90 deg through 4 slices
    assert summary["path_regions"] == len(summary["best_region_path"]) == 4
    assert summary["best_region_path_slices_deg"] == [0, 30, 60, 90]
    assert summary["path_distance_m"] == pytest.approx(0.2 / math.sqrt(6) * math.pi / 2)
    picture = tmp_path / "open-box" / "roadmap.png"
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_cli_exits_1_when_the_goal_is_unreachable(tmp_path):
    from click.testing import CliRunner

    from vimiqp.cli.roadmap import roadmap

    sc = tmp_path / "split.yaml"
    sc.write_text(SPLIT_BOX)
    result = CliRunner().invoke(roadmap, [str(sc), "--out", str(tmp_path)])
    assert result.exit_code == 1
    assert "no sequence of slices connects them" in result.output
    bad = tmp_path / "bad.yaml"
    bad.write_text(SPLIT_BOX.replace("start: [0.5, 0.1, 0]", "start: [0.5, 0.05, 0]"))
    assert CliRunner().invoke(roadmap, [str(bad), "--out", str(tmp_path)]).exit_code == 2
