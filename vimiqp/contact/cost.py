"""The cost J of a contact solution, evaluated from its arrays alone (paper Sec. IV-C).

The model writes J in epigraph form for the outer approximation
(``vimiqp.contact.model.add_cost``); this is the same J with true squares and the
robustness margin at its best for the given forces, so that any two solutions of the
same steps (a plan stitched from windows, or one call over the whole plan) compare on
one number.
"""

from __future__ import annotations

import math

import numpy as np

from vimiqp.contact.decode import ContactSolution
from vimiqp.contact.problem import CtoProblem


def solution_cost(problem: CtoProblem, solution: ContactSolution) -> float:
    """J = w_f sum |f|^2 + w_a sum |a|^2 - w_m sum beta over the optimised steps.

    f: each finger's force (N, world frame; fn^2 + ft^2 on its facet); a: each finger's
    acceleration by second differences (m/s^2), for the steps with two positions before
    them (the window's boundary's, else none); beta (N): the distance of the force to its
    friction cone's edge, mu fn - |ft| scaled by 1/sqrt(1 + mu^2), capped at the widest
    cone's, zero off contact (Fig. 6)."""
    o = problem.options
    forces = float(np.sum(solution.forces ** 2))
    margin = sum(_margin(problem, solution, c, i) for c in range(problem.fingers)
                 for i in range(len(problem.steps)))
    return o.weight_force * forces + o.weight_acceleration * _accelerations(problem, solution) \
        - o.weight_margin * margin


def relative_gap(objective: float | None, bound: float | None) -> float | None:
    """(J - bound) / |J| (|J| at least 1e-6), never below 0; None without both."""
    if objective is None or bound is None:
        return None
    return max(objective - bound, 0.0) / max(abs(objective), 1e-6)


def _accelerations(problem: CtoProblem, solution: ContactSolution) -> float:
    """Sum of squared finger accelerations (m^2/s^4) where two earlier positions exist."""
    positions = solution.positions  # C x W x 2
    if problem.boundary is not None:
        before = np.stack([problem.boundary.positions_before, problem.boundary.positions],
                          axis=1)
        positions = np.concatenate([before, positions], axis=1)
    if positions.shape[1] < 3:
        return 0.0
    second = positions[:, 2:] - 2 * positions[:, 1:-1] + positions[:, :-2]
    return float(np.sum((second / problem.dt**2) ** 2))


def _margin(problem: CtoProblem, solution: ContactSolution, c: int, i: int) -> float:
    """beta of finger c at the i-th optimised step (N)."""
    facet = int(solution.facets[c, i])
    if facet < 0:
        return 0.0
    t = problem.first_step + i
    mu = problem.mu_finger
    scale = 1.0 / math.sqrt(1 + mu * mu)
    force = solution.forces[c, i]
    normal = float(force @ problem.facet_normal[t, facet])
    tangential = float(force @ problem.facet_tangent[t, facet])
    beta = scale * (mu * normal - abs(tangential))
    return min(max(beta, 0.0), problem.widest_margin)
