"""The holding LP (vimiqp.contact.holding): it rejects only poses that are impossible by
hand calculation, and every shipped scenario's start and goal passes (issue #20)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from vimiqp.contact.holding import holding_at_rest
from vimiqp.scenario import Environment, Fingers, Friction, ObjectShape, Pose, Scenario
from vimiqp.scenario.reader import load_scenario
from vimiqp.search.proofs import disprove

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
SQUARE = ((-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1))
BOX = Environment(((-1.0, 0.0), (1.0, 0.0), (1.0, 1.0), (-1.0, 1.0)))
AIR = (0.0, 0.5, 0.0)
FLOOR = (0.0, 0.1, 0.0)
AGAINST_WALL = (-0.9, 0.5, 0.0)  # the left facet flush with the wall x = -1, in the air


def _square(mass: float, plane: str = "sagittal", count: int = 2, force: float = 10.0,
            mu_wall: float = 0.1) -> Scenario:
    return Scenario(name="square", plane=plane, object=ObjectShape(SQUARE, mass),  # type: ignore[arg-type]
                    environment=BOX, start=Pose(*FLOOR), goal=Pose(*FLOOR),
                    friction=Friction(environment=mu_wall), fingers=Fingers(count, force))


def _held(scenario: Scenario, pose: tuple[float, float, float]) -> bool:
    return holding_at_rest(scenario, pose, scenario.planner).held


def test_ten_kg_in_the_air_cannot_be_held_by_two_10_N_fingers() -> None:
    """2 x 10 N = 20 N < 10 kg x 9.81 m/s^2 = 98.1 N."""
    assert not _held(_square(10.0), AIR)


def test_the_finger_bound_is_exact_at_the_weight() -> None:
    """2 kg weighs 19.62 N <= 20 N (a finger under the com lifts it); 2.05 kg, 20.11 N."""
    assert _held(_square(2.0), AIR)
    assert not _held(_square(2.05), AIR)


def test_more_fingers_hold_more() -> None:
    """10 fingers of 10 N: 100 N >= 98.1 N."""
    assert _held(_square(10.0, count=10), AIR)


def test_the_floor_holds_any_weight() -> None:
    """Unbounded normal forces at the two floor contacts carry 100 kg, no finger needed."""
    assert _held(_square(100.0, count=1, force=0.0), FLOOR)


def test_a_wall_with_little_friction_does_not_help_enough() -> None:
    """Against a wall (mu 0.1), in the air, 10 kg: the fingers give at most 20 N upwards
    and press it on the wall with at most 20 N, whose friction carries at most 2 N:
    22 N < 98.1 N."""
    assert not _held(_square(10.0), AGAINST_WALL)
    assert _held(_square(2.0), AGAINST_WALL)  # 19.62 N: the fingers alone carry it


def test_the_traversal_plane_needs_no_force() -> None:
    """Gravity is out of the plane: a 100 kg block is still with no finger force at all."""
    assert _held(_square(100.0, plane="traversal", count=1, force=0.0), AIR)


@pytest.mark.parametrize("file", sorted(SCENARIOS.glob("*.yaml")), ids=lambda p: p.stem)
def test_no_shipped_scenario_is_disproved(file: Path) -> None:
    scenario = load_scenario(file)
    assert disprove(scenario, scenario.planner) is None


def test_disprove_names_the_goal_pose() -> None:
    scenario = dataclasses.replace(_square(10.0), goal=Pose(*AIR))
    found = disprove(scenario, scenario.planner)
    assert found is not None and found.which == "goal" and found.pose == Pose(*AIR)


def test_a_square_balanced_on_a_pillar_corner_needs_no_finger() -> None:
    """10 kg at 45 degrees, its lowest vertex on the top corner of a pillar, its centre of
    mass straight above: the corner's normal force carries it (no torque), zero fingers."""
    pillar = ((-0.05, 0.0), (0.05, 0.0), (0.05, 0.3), (-0.05, 0.3))
    scenario = dataclasses.replace(_square(10.0, count=1, force=0.0),
                                   environment=Environment(BOX.boundary, (pillar,)))
    assert _held(scenario, (0.05, 0.3 + 0.1 * 2**0.5, 0.785398163397448))
    assert not _held(scenario, (0.05, 0.3 + 0.1 * 2**0.5 + 0.01, 0.785398163397448))
