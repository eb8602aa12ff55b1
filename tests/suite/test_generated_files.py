"""scenarios/generated/ is the generator's output for seed 0, and every task in it is a
valid scenario whose start and goal poses are free and at rest (shapely, not the planner's
geometry)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from tests.paths import SCENARIOS
from vimiqp.scenario import Pose, Scenario
from vimiqp.scenario.reader import load_scenario
from vimiqp.suite.classes import CLASSES
from vimiqp.suite.generate import DEFAULT_PER_CLASS, DEFAULT_SEED, generate_suite
from vimiqp.suite.shapes import SHAPE_KINDS
from vimiqp.suite.writer import write_suite

GENERATED = SCENARIOS / "generated"
FILES = sorted(GENERATED.glob("*.yaml"))
TOUCH = 1e-5  # m: a vertex this close to a surface rests on it
FREE = 1e-6  # m: the scenario format's tolerance for a resting pose


def test_the_committed_files_are_the_generators_output_for_seed_0(tmp_path: Path) -> None:
    write_suite(generate_suite(DEFAULT_SEED, DEFAULT_PER_CLASS), tmp_path, DEFAULT_SEED)
    made = sorted(p.name for p in tmp_path.iterdir())
    assert made == sorted(p.name for p in GENERATED.iterdir())
    for name in made:
        assert (GENERATED / name).read_bytes() == (tmp_path / name).read_bytes(), name


def test_forty_tasks_five_of_every_class_and_every_object_kind() -> None:
    names = [load_scenario(f).name for f in FILES]
    assert len(names) >= 40
    for task_class in CLASSES:
        assert sum(n.startswith(task_class + "-") for n in names) == DEFAULT_PER_CLASS
    kinds = {n.rsplit("-", 1)[1] for n in names}
    assert kinds == {k.lower() for k in SHAPE_KINDS}


def _placed(scenario: Scenario, pose: Pose) -> np.ndarray:
    c, s = math.cos(pose.theta), math.sin(pose.theta)
    return np.asarray(scenario.object.vertices) @ np.array([[c, s], [-s, c]]) + (pose.x, pose.y)


def _solid(scenario: Scenario) -> shapely.Geometry:
    """Everything that is not free space near the world: a frame around the boundary plus
    the obstacles."""
    inside = Polygon(scenario.environment.boundary)
    frame = inside.envelope.buffer(1.0).difference(inside)
    return shapely.union_all([frame, *map(Polygon, scenario.environment.obstacles)])


@pytest.mark.parametrize("file", FILES, ids=lambda p: p.stem)
def test_start_and_goal_are_free_and_at_rest(file: Path) -> None:
    scenario = load_scenario(file)  # validates, or raises
    solid = _solid(scenario)
    assert scenario.start != scenario.goal
    for what, pose in (("start", scenario.start), ("goal", scenario.goal)):
        body = Polygon(_placed(scenario, pose))
        assert body.is_valid
        # free: nothing of the object lies deeper than FREE in the solid
        assert body.buffer(-FREE).intersection(solid).area == 0.0, what
        if scenario.plane == "traversal":
            assert body.distance(solid) > TOUCH, what  # lies on the table, touching nothing
            continue
        # at rest: the centre of mass stands over the span of the contacts, which are the
        # object's vertices on a surface and the environment's corners on the object
        pts = _placed(scenario, pose)
        corners = np.asarray(scenario.environment.boundary)
        touching = np.vstack([pts[[shapely.Point(p).distance(solid) < TOUCH for p in pts]],
                              corners[[shapely.Point(p).distance(body) < TOUCH
                                       for p in corners]]])
        assert len(touching) >= 2 and np.ptp(touching[:, 1]) < TOUCH, what  # flat, level
        assert touching[:, 0].min() < body.centroid.x < touching[:, 0].max(), what
