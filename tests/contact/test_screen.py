"""The quasi-static screen's LP (vimiqp.contact.screen, issue #17) on hand-built knots
whose answer follows from statics: a knot fails only when no placement of the fingers,
with the environment's contacts, balances the load m (a - g), I alpha.

The object is the 0.2 m square of tests/scenes.py (0.1 kg unless said, 2 fingers of at
most 10 N, friction 0.1), in the sagittal plane of the 2 x 1 m box (floor y = 0)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from tests.scenes import square_scenario
from vimiqp.contact import screen
from vimiqp.contact.screen import Screening, screen_motion
from vimiqp.finger_limits import FingerLimits
from vimiqp.motion.sampling import Motion, knots
from vimiqp.scenario import Environment, Fingers, Scenario
from vimiqp.search.screening import ScreenTally, screened

DT = 0.1
AIR = (0.0, 0.5, 0.0)
FLOOR = (0.0, 0.1, 0.0)
DIAMOND = (0.0, 0.5, math.pi / 4)  # the square on a vertex, in the air


def _square(count: int = 2, force: float = 10.0, mass: float = 0.1,
            plane: str = "sagittal", limits: FingerLimits | None = None) -> Scenario:
    scenario = square_scenario(mass=mass, plane=plane)  # type: ignore[arg-type]
    return dataclasses.replace(scenario, fingers=Fingers(count, force,
                                                         limits or FingerLimits()))


def _at(scenario: Scenario, *poses: tuple[float, float, float]) -> Screening:
    """Screen the last of ``poses`` after two copies of the first (at rest before)."""
    history = [poses[0], poses[0]]
    return screen_motion(scenario, np.array(history + list(poses[1:] or poses[:1])), 2,
                         scenario.planner)


def _rising(acceleration: float) -> tuple[tuple[float, float, float], ...]:
    """Three knots: at rest at AIR, then one step up with ``acceleration`` (m/s^2)."""
    return (AIR, (AIR[0], AIR[1] + acceleration * DT**2, 0.0))


def test_a_square_in_the_air_is_held_by_one_finger_under_its_centre() -> None:
    assert _at(_square(), AIR).passed
    assert _at(_square(count=1), AIR).passed


def test_a_square_on_a_vertex_in_the_air_needs_two_fingers() -> None:
    """Each facet's cone (friction 0.1, 5.7 degrees) leans 45 degrees from the vertical:
    one finger cannot lift it, two on the lower facets can. The hull LP alone (one finger
    spread over both lower facets) would pass: the facet choices decide."""
    alone = _at(_square(count=1), DIAMOND)
    assert not alone.passed and not alone.inertial
    assert _at(_square(), DIAMOND).passed


def test_the_floor_holds_it_without_fingers() -> None:
    assert _at(_square(count=1, force=1e-6, mass=100.0), FLOOR).passed


def test_an_acceleration_beyond_the_force_bound_fails_but_holds_at_rest() -> None:
    """Two fingers push up with at most 2 x 10 / sqrt(1.01) = 19.90 N: 1.5 kg rises at
    most 19.90 / 1.5 - 9.81 = 3.46 m/s^2."""
    heavy = _square(mass=1.5)
    assert _at(heavy, *_rising(3.3)).passed
    fast = _at(heavy, *_rising(3.6))
    assert not fast.passed and fast.inertial and fast.failed_step == 2


def test_a_finger_that_reaches_only_a_side_facet_cannot_hold_it() -> None:
    """A workspace around the right facet only: its push is not balanced by anything."""
    right = ((0.09, 0.3), (0.2, 0.3), (0.2, 0.7), (0.09, 0.7))
    below = ((-0.2, 0.3), (0.2, 0.3), (0.2, 0.41), (-0.2, 0.41))
    assert not _at(_square(count=1, limits=FingerLimits(workspaces=(right,))), AIR).passed
    assert _at(_square(count=1, limits=FingerLimits(workspaces=(below,))), AIR).passed


PIT = Environment(((-1.0, 0.2), (-0.1, 0.2), (-0.1, 0.0), (0.1, 0.0), (0.1, 0.2),
                   (1.0, 0.2), (1.0, 1.0), (-1.0, 1.0)))  # a pit exactly the square's size


def test_in_a_pit_its_size_only_the_top_facet_takes_fingers() -> None:
    """Lifted 1 mm in the pit, the square touches only the pit's walls, whose friction
    opposes the rise: fingers that must keep their 2 mm radius clear of the walls reach
    only its top facet and can only push it down, so nothing lifts it, however slowly
    (not inertial). With a radius of zero a finger could push from below."""
    scenario = dataclasses.replace(_square(), environment=PIT)
    lifted = ((0.0, 0.1, 0.0), (0.0, 0.101, 0.0))
    stuck = _at(scenario, *lifted)
    assert not stuck.passed and not stuck.inertial
    thin = scenario.planner.with_overrides(finger_radius=0.0)
    poses = np.array([lifted[0], lifted[0], lifted[1]])
    assert screen_motion(scenario, poses, 2, thin).passed
    assert _at(scenario, (0.0, 0.1, 0.0)).passed  # at rest on the pit's floor


def test_a_slide_on_the_floor_needs_a_push_beyond_its_friction() -> None:
    """Sliding at 0.5 m/s the floor's friction is 0.1 m g = 0.098 N against the motion
    (the cone edge opposing the slip): two fingers of 0.04 N cannot keep the pace, of
    10 N they can. A slower slide has the same friction: the failure is not inertial."""
    slide = (FLOOR, (0.05, 0.1, 0.0), (0.10, 0.1, 0.0))
    history = np.array([FLOOR, *slide])
    assert screen_motion(_square(), history, 3, _square().planner).passed
    weak = screen_motion(_square(force=0.04), history, 3, _square().planner)
    assert not weak.passed and not weak.inertial


def test_the_table_resists_a_push_in_the_traversal_plane() -> None:
    """Sliding on the table costs the table's friction mu_g m g (0.29 N at the default
    mu_g 0.3): two fingers of 0.3 mu_g m g cannot push it; without gravity in the plane
    the square at rest needs no finger."""
    table = _square(plane="traversal")
    mu_g = table.friction.ground
    slide = np.array([AIR, AIR, (0.05, 0.5, 0.0), (0.10, 0.5, 0.0)])
    assert screen_motion(table, slide, 3, table.planner).passed
    weak = _square(plane="traversal", force=0.3 * mu_g * 0.1 * 9.81)
    assert not screen_motion(weak, slide, 3, weak.planner).passed
    assert _at(_square(plane="traversal", count=1, force=1e-6), AIR).passed


def test_an_inertial_failure_is_retried_slower_until_it_passes() -> None:
    """1.5 kg lifted 0.2 m: the fingers' 19.90 N leave 19.90 / 1.5 - 9.81 = 3.46 m/s^2.
    With 3 knots the lift needs 5.2 m/s^2, with 6 knots about 2.2: one retime."""
    scenario = _square(mass=1.5)
    options = scenario.planner
    target = (AIR[0], AIR[1] + 0.2, 0.0)

    class Tries:  # the one method of EdgeTries that screened() calls
        def slower(self, attempt: int, motion: Motion, scale: float) -> Motion:
            return Motion(knots([AIR, target], options.with_overrides(time_scale=scale)),
                          AIR, target, "straight")

    motion = Motion(knots([AIR, target], options), AIR, target, "straight")
    assert len(motion.poses) == 3
    tally = ScreenTally()
    kept = screened(scenario, options, Tries(), 0, motion, np.array([AIR, AIR]), 0,
                    tally)  # type: ignore[arg-type]
    assert kept is not None and len(kept.poses) == 6
    assert (tally.retimed, tally.retimed_passed, tally.screened_out) == (1, 1, 0)
    none = screened(scenario, options.with_overrides(screen_retimes=0), Tries(), 0, motion,
                    np.array([AIR, AIR]), 0, tally)  # type: ignore[arg-type]
    assert none is None and tally.screened_out == 1


@pytest.mark.parametrize("count", [2, 3])
def test_a_knot_costs_a_bounded_number_of_small_lps(monkeypatch, count: int) -> None:
    """The point of the screen: far cheaper than a contact call (0.1-3 s of MILPs). As
    work, not seconds (a loaded machine must pass too): each knot solves at most the hull
    LP and ``MAX_ASSIGNMENTS`` one-segment-per-finger LPs, of 3 balance rows (twice) plus
    one force bound per finger group and the table's octagons (none here)."""
    sizes: list[tuple[int, int]] = []
    solve = screen.linprog

    def counted(cost, A_ub, b_ub, **kwargs):  # noqa: N803 (scipy's names)
        sizes.append(A_ub.shape)
        return solve(cost, A_ub=A_ub, b_ub=b_ub, **kwargs)

    monkeypatch.setattr(screen, "linprog", counted)
    scenario = _square(count=count)
    poses = np.array([AIR] * 2 + [(0.0, 0.5 + 0.001 * k * k, 0.0) for k in range(1, 21)])
    verdict = screen_motion(scenario, poses, 2, scenario.planner)
    assert verdict.passed and verdict.knots == 20
    assert 20 <= len(sizes) <= 20 * (1 + screen.MAX_ASSIGNMENTS)  # measured: 20, the hull LP alone
    assert all(rows <= 6 + count for rows, _ in sizes)
