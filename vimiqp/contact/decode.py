"""Decode a solved CTO model into plain arrays, and measure its exact physics."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyomo.environ as pyo

from vimiqp.contact.problem import CtoProblem


@dataclass(frozen=True)
class ContactSolution:
    """Fingers and environment forces over the optimised steps (world frame, SI).

    Arrays are indexed [finger, step - first_step]; ``facets`` holds -1 off contact.
    """

    first_step: int
    positions: np.ndarray  # C x W x 2 (m)
    forces: np.ndarray  # C x W x 2 (N), applied by the finger to the object
    facets: np.ndarray  # C x W (int)
    s: np.ndarray  # C x W, position along the facet (0..1)
    env_forces: np.ndarray  # E x 2 (N), one per problem.env_contacts entry
    ground_forces: np.ndarray  # G x 2 (N), one per problem.ground entry


def decode(m: pyo.ConcreteModel, P: CtoProblem) -> ContactSolution:  # noqa: N803
    """Read the solution loaded into ``m``."""
    steps = list(P.steps)
    C, W = P.fingers, len(steps)  # noqa: N806
    pos = np.zeros((C, W, 2))
    force = np.zeros((C, W, 2))
    facets = -np.ones((C, W), dtype=int)
    s = np.zeros((C, W))
    for c in range(C):
        for i, t in enumerate(steps):
            pos[c, i] = (pyo.value(m.px[c, t]), pyo.value(m.py[c, t]))
            force[c, i] = (pyo.value(m.lx[c, t]), pyo.value(m.ly[c, t]))
            on = [f for f in P.facets if pyo.value(m.T[c, f, t]) > 0.5]
            facets[c, i] = on[0] if on else -1
            s[c, i] = pyo.value(m.s[c, t])
            if not on:
                force[c, i] = 0.0  # CT6 makes it zero; drop solver round-off
    env = np.zeros((len(P.env_contacts), 2))
    for e, contact in enumerate(P.env_contacts):
        if contact.step in P.steps:
            for r, ray in enumerate(contact.rays):
                env[e] += max(pyo.value(m.u[e, r]), 0.0) * np.asarray(ray)
    ground = np.zeros((len(P.ground), 2))
    for g, gc in enumerate(P.ground):
        if gc.fixed_force is not None:
            ground[g] = gc.fixed_force
        elif gc.step in P.steps:
            ground[g] = (pyo.value(m.gx[g]), pyo.value(m.gy[g]))
    return ContactSolution(P.first_step, pos, force, facets, s, env, ground)


def residuals(P: CtoProblem, sol: ContactSolution) -> tuple[float, float]:  # noqa: N803
    """Worst force (N) and torque (N m) balance residuals, recomputed with exact cross
    products from the decoded positions and forces (not the model's envelope)."""
    forces, torques = step_residuals(P, sol)
    return float(forces.max(initial=0.0)), float(torques.max(initial=0.0))


def step_residuals(P: CtoProblem, sol: ContactSolution  # noqa: N803
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Each optimised step's force (N) and torque (N m, about the com) balance residual,
    with exact cross products from the decoded positions and forces."""
    forces, torques = [], []
    for i, t in enumerate(P.steps):
        com = P.com[t]
        total = sol.forces[:, i].sum(axis=0)
        torque = sum(_cross(sol.positions[c, i] - com, sol.forces[c, i])
                     for c in range(P.fingers))
        for e, contact in enumerate(P.env_contacts):
            if contact.step == t:
                total = total + sol.env_forces[e]
                torque += _cross(np.asarray(contact.point) - com, sol.env_forces[e])
        for g, gc in enumerate(P.ground):
            if gc.step == t:
                total = total + sol.ground_forces[g]
                torque += _cross(np.asarray(gc.point) - com, sol.ground_forces[g])
        inertial = P.mass * (P.acceleration[t] - P.gravity)
        forces.append(float(np.linalg.norm(total - inertial)))
        torques.append(abs(torque - P.inertia * P.angular_acceleration[t]))
    return np.array(forces), np.array(torques, dtype=float)


def _cross(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])
