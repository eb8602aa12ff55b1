"""The pieces under the simulation: frames, the MJCF, the finger schedule, the plan's
continuous motion, the options, and the records in plan and simulation files."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from tests.simulate import plans as P
from tests.synthetic_plans import DT, block_resting_on_floor
from vimiqp.errors import OptionsError, PlanFileError, SimulationError
from vimiqp.planfile import SimulationStats, plan_from_dict, plan_to_dict, read_plan, write_plan
from vimiqp.simulate import SimulationOptions, simulate_plan
from vimiqp.simulate.model import PlaneMap, build_scene, world_pieces
from vimiqp.simulate.schedule import PlannedPath, finger_schedule


@pytest.mark.parametrize("plane", ["sagittal", "traversal"])
def test_the_hinge_angle_is_the_plans_theta(plane: str) -> None:
    """Placed at (x, y, theta), the MuJoCo body's origin is at the plan's (x, y) and its
    x axis at the plan's R(theta) (1, 0), in both planes (sagittal: plan y is MuJoCo z)."""
    import mujoco

    plan = P.carried() if plane == "sagittal" else P.pushed()
    scene = build_scene(plan, SimulationOptions(), 10.0)
    model = mujoco.MjModel.from_xml_string(scene.xml)
    data = mujoco.MjData(model)
    x, y, theta = 0.1, 0.35, 0.4
    for name, value in (("object_x", x), ("object_y", y), ("object_theta", theta)):
        data.qpos[model.joint(name).qposadr[0]] = value
    mujoco.mj_forward(model, data)
    body = model.body("object").id
    pm = PlaneMap(plane)
    assert pm.planar(data.xpos[body]) == pytest.approx((x, y))
    axis = data.xmat[body].reshape(3, 3)[:, 0]
    assert pm.planar(axis) == pytest.approx((math.cos(theta), math.sin(theta)))
    gravity = model.opt.gravity
    assert gravity == pytest.approx((0.0, 0.0, -9.81))


def test_the_world_pieces_tile_the_solid() -> None:
    """The convex pieces of the resting block's box cover the frame minus the free space."""
    plan = block_resting_on_floor()
    pieces = world_pieces(plan, pad=0.2)
    area = sum(abs(0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]))
               for p in pieces)
    assert area == pytest.approx(1.4 * 1.4 - 1.0 * 1.0)


def test_the_model_has_the_plans_mass_inertia_and_friction() -> None:
    import mujoco

    plan = P.carried()
    model = mujoco.MjModel.from_xml_string(build_scene(plan, SimulationOptions(), 7.0).xml)
    body = model.body("object")
    assert body.mass[0] == pytest.approx(plan.object.mass)
    assert body.inertia[1] == pytest.approx(plan.object.inertia)  # about the hinge (-y)
    assert model.geom("finger0").friction[0] == pytest.approx(plan.friction_finger)
    assert model.geom("world0").friction[0] == pytest.approx(plan.friction_environment)
    assert model.actuator("finger0_x").forcerange == pytest.approx((-7.0, 7.0))


def test_each_window_carries_the_forces_of_its_knot() -> None:
    """Window k runs from half a step before knot k-1 to half a step before knot k (the
    last to knot N-1) with knot k's forces; a contact rides on its body point."""
    plan = P.carried(steps=5)
    windows = finger_schedule(plan, 0.002)
    assert [w.knot for w in windows] == list(range(5))
    assert windows[0].t_start == pytest.approx(-1.5 * DT)
    assert windows[2].t_start == pytest.approx(0.5 * DT)
    assert windows[-1].t_end == pytest.approx(plan.steps[-1].t)
    for w in windows:
        assert [leg.force for leg in w.legs] == [f.force for f in plan.steps[w.knot].fingers]
        assert windows[0].legs[0].body_point == pytest.approx((-0.102, 0.0))


def test_the_continuous_motion_has_the_plans_velocity_between_knots() -> None:
    """The plan's motion in time passes within dt^2 |a| / 8 of every knot and has the
    plan's velocity (q[k] - q[k-1]) / dt at the middle of each interval."""
    plan = P.carried(steps=12)
    path = PlannedPath(plan)
    y = np.array([s.pose[1] for s in plan.steps])
    a = P.accelerations(y)
    for k in range(1, len(y)):
        pose, velocity = path.at(plan.steps[k].t - DT / 2)
        assert velocity[1] == pytest.approx((y[k] - y[k - 1]) / DT)
    for k in range(len(y) - 1):
        pose, _ = path.at(plan.steps[k].t)
        assert pose[1] - y[k] == pytest.approx(a[k + 1] * DT**2 / 8, abs=1e-12)


def test_a_plan_that_cannot_be_driven_is_bad_input() -> None:
    plan = P.carried(steps=4)
    steps = list(plan.steps)
    f0, f1 = steps[2].fingers
    steps[2] = dataclasses.replace(steps[2], fingers=(dataclasses.replace(f0, facet=9), f1))
    with pytest.raises(PlanFileError, match=r"steps\[2\].fingers\[0\].facet"):
        simulate_plan(dataclasses.replace(plan, steps=tuple(steps)))
    with pytest.raises(PlanFileError, match="no steps"):
        simulate_plan(dataclasses.replace(plan, steps=(), status="exhausted"))


@pytest.mark.parametrize(("field", "value"), [
    ("timestep", 0.0), ("kp", -1.0), ("solimp", (0.9, 1.2, 0.001, 0.5, 2.0)),
    ("solref_timeconst", 1e-4), ("impratio", 0.5), ("position_tolerance", math.nan)])
def test_options_name_the_bad_field(field: str, value: object) -> None:
    with pytest.raises(OptionsError, match=f"simulation.{field}"):
        SimulationOptions(**{field: value})  # type: ignore[arg-type]


def test_a_timestep_that_does_not_divide_the_plans_dt_is_refused() -> None:
    with pytest.raises(SimulationError, match="timestep"):
        simulate_plan(P.carried(steps=3), SimulationOptions(timestep=0.0003,
                                                             solref_timeconst=0.02))


def test_the_finger_force_limit_is_a_plan_file_key(tmp_path: Path) -> None:
    """fingers.max_force is written when known, read back, optional in old files, checked."""
    plan = dataclasses.replace(P.carried(steps=3), finger_max_force=7.5)
    path = write_plan(plan, tmp_path / "plan.json")
    assert json.loads(path.read_text())["fingers"] == {"max_force": 7.5}
    assert read_plan(path).finger_max_force == 7.5
    old = plan_to_dict(dataclasses.replace(plan, finger_max_force=None))
    assert "fingers" not in old and plan_from_dict(old).finger_max_force is None
    with pytest.raises(PlanFileError, match="fingers.max_force"):
        plan_from_dict(old | {"fingers": {"max_force": -1}})


def test_the_simulation_record_round_trips_in_stats(tmp_path: Path) -> None:
    sim = simulate_plan(P.carried(steps=4, rise=0.01))
    plan = P.carried(steps=4, rise=0.01)
    plan = dataclasses.replace(plan, stats=dataclasses.replace(plan.stats,
                                                               simulation=sim.stats()))
    back = read_plan(write_plan(plan, tmp_path / "plan.json")).stats.simulation
    assert isinstance(back, SimulationStats) and back == sim.stats()
    assert back.passed and back.worst_tracking_error_m is not None
    assert json.loads(json.dumps(sim.as_dict()))["format"] == "vimiqp.simulation/1"


def test_the_same_plan_simulates_the_same() -> None:
    """Determinism: two runs of one plan give the same knots, bit for bit (only the wall
    time differs)."""
    plan = P.forces_scaled(P.carried(steps=6, rise=0.01), 0.5)
    first, second = simulate_plan(plan), simulate_plan(plan)
    assert first.knots == second.knots and first.diagnosis == second.diagnosis
