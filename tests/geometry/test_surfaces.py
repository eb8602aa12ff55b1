"""Knots settled onto the surfaces they nearly touch (issue #13: a force only where bodies
touch). Each case states where the square must end up and checks its gaps to the walls."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import Polygon

from tests.scenes import BOX, SQUARE, square_scenario
from vimiqp.geometry.polygons import to_world
from vimiqp.geometry.surfaces import settle_pose, world_surfaces
from vimiqp.scenario import Environment

SNAP = 2e-3  # m, the default contact_snap


def _lowest(pose: np.ndarray) -> float:
    """Height of the square's lowest vertex above the floor y = 0 (m)."""
    return float(np.min(to_world(np.asarray(SQUARE), tuple(pose))[:, 1]))


def test_a_hovering_tilted_square_is_set_down_on_its_lowest_corner() -> None:
    shape = square_scenario().object
    pose = np.array([0.0, 0.1 + 1.3e-3, 0.01])
    settled = settle_pose(shape, pose, world_surfaces(BOX), SNAP)
    assert _lowest(settled) == pytest.approx(0.0, abs=1e-10)
    # a small move (the arc of the radius of gyration counted), no larger than the gap
    rho = shape.radius_of_gyration
    assert math.hypot(*(settled[:2] - pose[:2])) + rho * abs(settled[2] - pose[2]) <= 1.3e-3


def test_a_sunken_square_is_lifted_onto_the_floor() -> None:
    shape = square_scenario().object
    settled = settle_pose(shape, np.array([0.3, 0.1 - 5e-4, 0.0]), world_surfaces(BOX), SNAP)
    assert settled == pytest.approx([0.3, 0.1, 0.0], abs=1e-10)


def test_a_square_beyond_the_snap_distance_is_left_alone() -> None:
    shape = square_scenario().object
    pose = np.array([0.0, 0.1 + 3e-3, 0.0])
    assert settle_pose(shape, pose, world_surfaces(BOX), SNAP) == pytest.approx(pose)


def test_in_a_slot_one_millimetre_wide_no_wall_pushes_across_a_gap() -> None:
    """Walls at x = +-0.1005, the square centred between them. Settling may close one
    wall, or both by tilting the square (then its opposite corners really touch them);
    whatever it does, every wall within 1e-4 m of a vertex is touched exactly, and the
    square is inside the slot."""
    slot = Environment(boundary=((-0.1005, 0.0), (0.1005, 0.0), (0.1005, 1.0),
                                 (-0.1005, 1.0)))
    shape = square_scenario(environment=slot).object
    settled = settle_pose(shape, np.array([0.0, 0.5, 0.0]), world_surfaces(slot), SNAP)
    xs = to_world(np.asarray(SQUARE), tuple(settled))[:, 0]
    gaps = np.concatenate([xs + 0.1005, 0.1005 - xs])
    assert np.all(gaps >= -1e-10)
    near = gaps[gaps <= 1e-4]
    assert len(near) >= 1 and np.all(near <= 1e-10)


def test_a_corner_below_a_facet_is_closed_onto_it() -> None:
    """A step's corner at (0, 0.2) 1 mm below the square's bottom facet."""
    step = Environment(boundary=((-1.0, 0.0), (0.0, 0.0), (0.0, 0.2), (1.0, 0.2), (1.0, 1.0),
                                 (-1.0, 1.0)))
    shape = square_scenario(environment=step).object
    surfaces = world_surfaces(step)
    assert [tuple(c) for c in surfaces.corners] == [(0.0, 0.2)]
    pose = np.array([-0.05, 0.3 + 1e-3, 0.0])
    settled = settle_pose(shape, pose, surfaces, SNAP)
    outline = Polygon(to_world(np.asarray(SQUARE), tuple(settled)))
    assert outline.exterior.distance(Polygon([(0, 0.2), (0, 0.2 - 1e-9), (1e-9, 0.2)])) \
        == pytest.approx(0.0, abs=1e-8)
    assert math.isclose(settled[2], 0.0, abs_tol=1e-9)
