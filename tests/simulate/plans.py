"""Hand-checked plans for the simulation tests, exact in the plan's own physics.

Each builder computes its forces with plain numpy from the motion (backward second
differences, the object at rest before step 0, plan-format rule 5), like
tests/synthetic_plans.py, whose square, box and conventions it reuses: a 0.2 m square of
0.1 kg, facets 0 bottom, 1 right, 2 top, 3 left. Motions are eased with a smoothstep, as
the planner's are (docs/design.md, "Knots"), so the object starts and ends at rest and its
acceleration changes gently. Units: m, s, N, kg; poses (x, y, theta) with theta in rad.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from tests.synthetic_plans import DT, HALF, MASS, OFF, _plan
from vimiqp.planfile import ContactForce, FingerState, Plan, Step

G = 9.81  # m/s^2
MU_FINGER = 0.3  # the fingers' friction in these plans (as in tests/synthetic_plans.py)


def eased(steps: int, distance: float) -> np.ndarray:
    """Positions 0 .. distance over ``steps`` knots by a smoothstep 3u^2 - 2u^3."""
    u = np.linspace(0.0, 1.0, steps)
    return distance * (3 * u**2 - 2 * u**3)


def accelerations(x: np.ndarray) -> np.ndarray:
    """Backward second differences (m/s^2) with the object at rest before step 0."""
    padded = np.concatenate([[x[0], x[0]], x])
    return (padded[2:] - 2 * padded[1:-1] + padded[:-2]) / DT**2


def carried(steps: int = 20, rise: float = 0.1, margin: float = 1.5) -> Plan:
    """Two fingers squeeze the square's left and right facets at the height of its centre
    of mass and lift it ``rise`` m through the air, then hold it still. Each carries half
    of m (a + g) by friction; the squeeze is ``margin`` times the least the cone allows
    (margin 1.5: each contact uses two thirds of its friction cone)."""
    box = ((-0.5, 0.0), (0.5, 0.0), (0.5, 1.5), (-0.5, 1.5))
    y = 0.3 + eased(steps, rise)
    out = []
    for i, a in enumerate(accelerations(y)):
        lift = MASS * (a + G) / 2
        squeeze = margin * lift / MU_FINGER
        fingers = (FingerState((-HALF, y[i]), (squeeze, lift), 3),
                   FingerState((HALF, y[i]), (-squeeze, lift), 1))
        out.append(Step(t=i * DT, pose=(0.0, float(y[i]), 0.0), fingers=fingers))
    return _plan("carried", "sagittal", box, tuple(out), friction_finger=MU_FINGER)


def forces_scaled(plan: Plan, factor: float) -> Plan:
    """The same plan with every finger force multiplied by ``factor``."""
    steps = tuple(dataclasses.replace(s, fingers=tuple(
        dataclasses.replace(f, force=(factor * f.force[0], factor * f.force[1]))
        for f in s.fingers)) for s in plan.steps)
    return dataclasses.replace(plan, steps=steps)


def pushed(steps: int = 20, distance: float = 0.2, wall: float | None = None,
           mu_ground: float = 0.3) -> Plan:
    """Top view: one finger on the left facet pushes the square ``distance`` m along +x
    over a table. While it moves, each vertex drags mu m g / 4 against the motion; the
    finger gives that friction plus m a. With ``wall`` the table ends at x = ``wall``, so
    a plan that goes further pushes the square through the wall."""
    right = 1.0 if wall is None else wall
    table = ((-0.5, -0.5), (right, -0.5), (right, 0.5), (-0.5, 0.5))
    x = eased(steps, distance)
    friction = mu_ground * MASS * G
    out = []
    for i, a in enumerate(accelerations(x)):
        moving = i > 0 and x[i] > x[i - 1]
        push = MASS * a + (friction if moving else 0.0)
        ground = tuple(ContactForce(point=(x[i] + vx, vy), force=(-friction / 4, 0.0))
                       for vx, vy in ((-HALF, -HALF), (HALF, -HALF), (HALF, HALF), (-HALF, HALF))
                       ) if moving else ()
        fingers = (FingerState((x[i] - HALF, 0.0), (push, 0.0), 3),
                   FingerState((-0.4, 0.4), OFF, None))
        out.append(Step(t=i * DT, pose=(float(x[i]), 0.0, 0.0), fingers=fingers,
                        ground_forces=ground))
    name = "pushed" if wall is None else "pushed-into-wall"
    return _plan(name, "traversal", table, tuple(out), friction_ground=mu_ground)
