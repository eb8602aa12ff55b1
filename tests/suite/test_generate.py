"""The generator: seeded and pure, and each class is built as its docstring says (the
geometric facts its solution argument rests on, checked with shapely)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Polygon

from vimiqp.suite.classes import (
    CLASSES,
    GeneratedTask,
    GeneratorError,
    _adjacent_pairs,
    pivot_corner,
)
from vimiqp.suite.generate import generate_suite
from vimiqp.suite.shapes import _centred, make_shape, resting_facets, world_vertices
from vimiqp.suite.writer import write_suite

SUITE = generate_suite(0, 5)


def _tasks(task_class: str) -> list[GeneratedTask]:
    return [t for t in SUITE if t.task_class == task_class]


def _body(task: GeneratedTask, pose: tuple[float, float, float]) -> Polygon:
    return Polygon(world_vertices(task.shape.vertices, *pose))


def _free(task: GeneratedTask) -> shapely.Geometry:
    return Polygon(task.boundary).difference(shapely.union_all(
        [Polygon(o) for o in task.obstacles]))


def test_the_same_seed_gives_the_same_tasks_and_another_seed_others() -> None:
    assert generate_suite(0, 5) == SUITE
    assert generate_suite(1, 5) != SUITE
    assert len(SUITE) == 5 * len(CLASSES) and len({t.name for t in SUITE}) == len(SUITE)


def test_the_generator_leaves_numpys_global_random_state_alone() -> None:
    np.random.seed(7)
    expected = np.random.random(3)
    np.random.seed(7)
    generate_suite(3, 2)
    assert np.array_equal(np.random.random(3), expected)


def test_one_class_does_not_shift_the_tasks_of_the_next() -> None:
    """Each class draws from its own child generator: fewer tasks of every class leave the
    first tasks of each class as they were."""
    small = {t.name: t for t in generate_suite(0, 2)}
    assert all(small[t.name] == t for t in SUITE if t.name in small)
    assert len(small) == 2 * len(CLASSES)


def test_writing_a_smaller_suite_removes_the_old_files(tmp_path: Path) -> None:
    write_suite(SUITE, tmp_path, 0)
    write_suite(SUITE[:3], tmp_path, 0)
    assert sorted(p.stem for p in tmp_path.glob("*.yaml")) == sorted(t.name for t in SUITE[:3])


def test_a_rectangle_rests_on_each_side_and_a_right_triangle_on_its_legs_and_hypotenuse() -> None:
    rng = np.random.default_rng(0)
    assert sorted(f.theta_deg for f in resting_facets(make_shape("rectangle", rng))) == [
        -90.0, 0.0, 90.0, 180.0]
    triangle = make_shape("triangle", rng)
    assert len(resting_facets(triangle)) == 3
    assert Polygon(make_shape("hourglass", rng).vertices).is_valid  # simple, non-convex


def test_a_t_with_a_heavy_stem_cannot_tip_off_its_bar_over_one_corner() -> None:
    """Why pivot-corner leaves the T out: unless its stem is light (11 % of the sizes drawn),
    its centre of mass stands above the bar's top, the bar's side is no resting facet, and
    the bar facet has no resting neighbour to tip onto."""
    tee = _centred("T", (), [(-0.25, 0), (0.25, 0), (0.25, 0.12), (0.06, 0.12), (0.06, 0.52),
                             (-0.06, 0.52), (-0.06, 0.12), (-0.25, 0.12)])
    bar_facets = [f for f in resting_facets(tee) if abs(f.length - 0.5) < 1e-6]
    assert len(bar_facets) == 1
    assert not any(bar_facets[0] in (f, g) for f, g, _ in _adjacent_pairs(tee))
    square = make_shape("square", np.random.default_rng(0))
    assert len(_adjacent_pairs(square)) == 8  # each side onto either neighbour
    triangle = _centred("triangle", (), [(0, 0), (1, 0), (1.2, 0.1)])  # a flat sliver
    with pytest.raises(GeneratorError, match="no two neighbouring resting facets"):
        pivot_corner(np.random.default_rng(0), triangle)


def test_push_floor_keeps_height_and_orientation() -> None:
    for t in _tasks("push-floor"):
        assert t.goal[1:] == t.start[1:] and abs(t.goal[0] - t.start[0]) >= 0.25


def test_pivot_corner_keeps_one_corner_in_place_on_the_floor() -> None:
    for t in _tasks("pivot-corner"):
        before = world_vertices(t.shape.vertices, *t.start)
        after = world_vertices(t.shape.vertices, *t.goal)
        moved = np.hypot(*(after - before).T)
        corner = int(np.argmin(moved))
        assert moved[corner] < 1e-5 and abs(before[corner, 1]) < 1e-5, t.name
        assert 0 < abs(t.goal[2]) <= 90


def test_lift_step_ends_on_the_step() -> None:
    for t in _tasks("lift-step"):
        assert abs(_body(t, t.goal).bounds[1] - t.fact("step_m")) < 1e-5
        assert abs(_body(t, t.start).bounds[1]) < 1e-5


def test_insert_slot_ends_inside_a_slot_taller_than_the_object() -> None:
    for t in _tasks("insert-slot"):
        body = _body(t, t.goal)
        height = body.bounds[3] - body.bounds[1]
        assert 0.005 <= t.fact("slot_m") - height <= 0.03 + 1e-6
        inside = body.intersection(shapely.box(0, -10, 10, 10)).area / body.area
        assert inside > 0.5, t.name  # the centre of mass is inside too (test_generated_files)


def test_pull_hole_starts_down_a_hole_and_sticks_out_of_it() -> None:
    for t in _tasks("pull-hole"):
        body = _body(t, t.start)
        assert body.bounds[1] == pytest.approx(-t.fact("depth_m"), abs=1e-5)
        assert body.bounds[3] > 0.1 * (body.bounds[3] - body.bounds[1])
        assert 0.02 <= t.fact("clearance_m") <= 0.07 + 1e-6


@pytest.mark.parametrize("task_class", ["gap-sagittal", "gap-traversal"])
def test_the_gap_lets_the_object_through_flat_but_not_as_it_starts(task_class: str) -> None:
    for t in _tasks(task_class):
        turn = t.fact("pass_turn_deg")
        _, y0, _, y1 = Polygon(world_vertices(t.shape.vertices, 0, 0, turn)).bounds
        low = t.boundary[8][1]  # the floor wedge's tip, (0, low)
        for x in np.linspace(-1.0, 1.0, 21):  # straight through at mid-gap height
            pose = (float(x), low + 0.5 * t.fact("clearance_m") - y0, turn)
            assert _free(t).covers(_body(t, pose)) or abs(x) > 0.5, (t.name, x)
        assert y1 - y0 < t.fact("gap_m")
        if t.shape.kind != "square":  # a square is as high as it is wide
            assert t.fact("stand_height_m") > t.fact("gap_m"), t.name


def test_table_obstacles_block_the_straight_way_and_leave_a_wider_passage() -> None:
    for t in _tasks("table-obstacles"):
        line = LineString([t.start[:2], t.goal[:2]])
        assert any(line.intersects(Polygon(o)) for o in t.obstacles), t.name
        assert t.fact("passage_m") > 2 * t.shape.radius + 0.05
        for pose in (t.start, t.goal):  # the circumscribed disc is clear: any orientation
            disc = shapely.Point(pose[:2]).buffer(t.shape.radius)
            assert _free(t).covers(disc), t.name


def test_tasks_are_frozen() -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        SUITE[0].name = "x"  # type: ignore[misc]
    assert math.isfinite(SUITE[0].start[0])
