"""No-good cuts on the last optimised step's grasp (a search device, not the paper's
model): the arrivals a backtracked search gave up on (search/reentry.py, "Arrival
regrasps"). ``add_forbidden_grasps`` writes them into the contact model
(``vimiqp.contact.model.build_model``); every other schedule stays feasible.
"""

from __future__ import annotations

import itertools

import pyomo.environ as pyo

from vimiqp.contact.problem import CtoProblem, Grasp, Hold


def add_forbidden_grasps(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """For each forbidden grasp G, and its permutations where the fingers are
    interchangeable: sum_c [finger c holds otherwise than in G] >= 1 at the last step.

    A finger off in G holds otherwise when it is in contact. A finger on facet f at s0
    holds otherwise when it is off f, or, with ``regrasp_spacing`` d > 0 (metres), when
    it is on f but at least d from s0 along it: s <= s0 - d/L_f or s >= s0 + d/L_f, each
    side chosen by a binary (two per finger and grasp, only in these cuts). With d = 0 a
    grasp's facets alone are forbidden, wherever on them the fingers hold."""
    if not P.forbidden_grasps:
        return
    grasps = sorted(_with_mirrors(P), key=str)
    t = len(P.poses) - 1
    spacing = P.options.regrasp_spacing
    m.forbidden_grasps = pyo.ConstraintList()
    if spacing > 0:
        m.regrasp_side = pyo.Var(range(len(grasps)), m.C, [0, 1], domain=pyo.Binary)
    for i, grasp in enumerate(grasps):
        m.forbidden_grasps.add(
            sum(_held_otherwise(m, P, t, (i, c), hold, spacing) for c, hold in enumerate(grasp))
            >= 1)


def _with_mirrors(P: CtoProblem) -> set[Grasp]:  # noqa: N803
    grasps = set(P.forbidden_grasps)
    if not P.limits.distinguishes_fingers:
        grasps |= {tuple(g) for grasp in P.forbidden_grasps
                   for g in itertools.permutations(grasp)}
    return grasps


def _held_otherwise(m: pyo.ConcreteModel, P: CtoProblem, t: int,  # noqa: N803
                    key: tuple[int, int], hold: Hold, spacing: float):
    """1 or more when finger c (``key``: grasp i, finger c) does not hold ``hold`` at t."""
    i, c = key
    if hold is None:
        return m.contact[c, t]
    facet, s0 = hold
    off = 1 - m.T[c, facet, t]
    if spacing <= 0:
        return off
    ds = spacing / float(P.facet_length[facet])
    margin = P.options.facet_margin
    side = m.regrasp_side
    big = 1.0 + ds  # s in [0, 1]: a cut whose side is not chosen is slack
    terms = off
    if s0 - ds >= margin:  # else no point of the facet is that far below s0
        m.forbidden_grasps.add(m.s[c, t] <= s0 - ds + big * (1 - side[i, c, 0]))
        terms += side[i, c, 0]
    if s0 + ds <= 1.0 - margin:
        m.forbidden_grasps.add(m.s[c, t] >= s0 + ds - big * (1 - side[i, c, 1]))
        terms += side[i, c, 1]
    return terms
