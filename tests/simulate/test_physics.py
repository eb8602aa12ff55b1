"""The simulation's physical outcomes on small hand-checked plans (tests/simulate/plans.py).

A block at rest stays at rest on the floor that carries its weight; a carried block and a
pushed block follow their plans within 1 mm with the planned forces; halving a carry's
finger forces drops the block onto the floor; a plan that pushes a block through a wall
is stopped by the wall. Speed is measured by the simulation, never asserted here.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.simulate import plans as P
from tests.synthetic_plans import block_resting_on_floor
from vimiqp.simulate import Simulation, simulate_plan

WEIGHT = P.MASS * P.G  # N


def _y(sim: Simulation) -> np.ndarray:
    return np.array([k.simulated_pose[1] for k in sim.knots])


@pytest.mark.slow
def test_a_block_at_rest_stays_at_rest() -> None:
    """The square on the floor, fingers away: it does not move (within 0.1 mm), the floor
    carries exactly its weight at every step, and it passes."""
    plan = block_resting_on_floor(steps=20)
    sim = simulate_plan(plan)
    assert sim.passed and sim.first_divergence_step is None and not sim.dropped
    assert sim.worst_tracking_error < 1e-4
    for k in sim.knots:
        assert k.simulated_environment[1] == pytest.approx(WEIGHT, rel=0.01)
        assert abs(k.simulated_environment[0]) < 0.01 * WEIGHT


@pytest.mark.slow
def test_a_carried_block_follows_its_plan_within_1_mm() -> None:
    """Two fingers lift the square 0.1 m through the air in 2 s, each using two thirds of
    its friction cone: every vertex stays within 1 mm of its plan, and each finger passes
    on its planned force (within 2 % of the weight) at every step after the first (whose
    window is the rest before the plan, where the spheres settle into their contacts)."""
    plan = P.carried()
    sim = simulate_plan(plan)
    assert sim.passed and sim.worst_tracking_error < 1e-3
    assert sim.final_position_error < 1e-3 and sim.final_angle_error_deg < 0.1
    for k in sim.knots[1:]:
        for f in k.fingers:
            assert np.allclose(f.simulated_force, f.planned_force, atol=0.02 * WEIGHT)
            assert f.touching == 1.0


@pytest.mark.slow
def test_halved_finger_forces_drop_the_object() -> None:
    """The same carry with every finger force halved: the squeeze holds 0.75 of the weight
    by friction, so the square slips out of the grasp and lands on the floor (its centre
    0.1 m above it), far below the planned 0.4 m."""
    sim = simulate_plan(P.forces_scaled(P.carried(), 0.5))
    assert sim.dropped and not sim.passed
    assert _y(sim)[-1] == pytest.approx(P.HALF, abs=2e-3)
    assert sim.final_position_error == pytest.approx(0.4 - P.HALF, abs=3e-3)
    assert not sim.left_world


@pytest.mark.slow
def test_a_pushed_block_follows_its_plan_within_1_mm() -> None:
    """Top view: one finger pushes the square 0.2 m over a table against ground friction
    (0.3): it follows within 1 mm and the table's simulated friction is the planned
    mu m g whenever the plan has the square sliding."""
    plan = P.pushed()
    sim = simulate_plan(plan)
    assert sim.passed and sim.worst_tracking_error < 1e-3
    for k, step in zip(sim.knots[2:-1], plan.steps[2:-1], strict=True):
        planned = sum(f.force[0] for f in step.ground_forces)
        assert planned == pytest.approx(-0.3 * WEIGHT)
        assert k.simulated_ground[0] == pytest.approx(planned, rel=0.05)


@pytest.mark.slow
def test_a_plan_pushed_through_a_wall_is_stopped_by_the_wall() -> None:
    """The plan pushes the square 0.3 m although a wall stands at x = 0.25 (it fails rule 2):
    the square stops against the wall (centre at x = 0.15) and never passes it, the wall
    pushes back, and the simulation fails with the plan's missing contact named."""
    plan = P.pushed(distance=0.3, wall=0.25)
    sim = simulate_plan(plan)
    x = np.array([k.simulated_pose[0] for k in sim.knots])
    assert np.all(x <= 0.15 + 1e-3)
    assert x[-1] == pytest.approx(0.15, abs=2e-3)
    assert sim.knots[-1].simulated_environment[0] < -0.1
    assert not sim.passed and not sim.left_world
    assert sim.final_position_error == pytest.approx(0.15, abs=2e-3)
    assert "unplanned contact" in sim.diagnosis


def test_the_last_pose_is_where_the_final_error_is_measured() -> None:
    """The final errors are those of the last knot, and an angle error is in degrees."""
    sim = simulate_plan(P.carried(steps=6, rise=0.01))
    last = sim.knots[-1]
    assert sim.final_position_error == last.position_error
    assert sim.final_angle_error_deg == last.angle_error_deg
    assert last.step == 5 and math.isfinite(sim.wall_time_s)
