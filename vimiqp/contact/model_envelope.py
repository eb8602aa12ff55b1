"""The McCormick envelope of the contact point's torque (CT2, paper Sec. IV-C): w = s g,
with s the contact point (0..1 along the facet) and g = sum_f |b_f - a_f| fn_f, relaxed
piece by piece of s. ``add_envelope`` writes it into the contact model
(``vimiqp.contact.model.build_model``); ``wk[c, t, k]`` sums to w in the torque balance.
``add_exact_from_boundary``, built after it, makes w exact where s is known.
"""

from __future__ import annotations

import math

import numpy as np
import pyomo.environ as pyo

from vimiqp.contact.problem import CtoProblem


def add_envelope(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """Piecewise McCormick envelope of w = s * g (CT2, [18]), locally ideal form: one
    binary per piece of s, chosen only while in contact and kept across a sticking episode.
    With ``envelope_encoding`` "log" and equal pieces, ``add_log_envelope`` instead."""
    edges = list(P.envelope_edges)  # Python floats (see add_finger_contact)
    if P.options.envelope_encoding == "log" and len(edges) > 3 and not P.envelope_breaks:
        add_log_envelope(m, P, edges)
        return
    K = len(edges) - 1  # noqa: N806
    lo, hi = edges[0], edges[-1]
    g_max = _moment_bound(P)
    m.K = pyo.Set(initialize=range(K))
    m.y = pyo.Var(m.C, m.S, m.K, domain=pyo.Binary)
    m.sk = pyo.Var(m.C, m.S, m.K, bounds=(0.0, hi))
    m.gk = pyo.Var(m.C, m.S, m.K, bounds=(0.0, g_max))
    m.wk = pyo.Var(m.C, m.S, m.K, bounds=(0.0, g_max * hi))
    m.env = pyo.ConstraintList()
    for c in m.C:
        for t in m.S:
            m.env.add(sum(m.y[c, t, k] for k in m.K) == m.contact[c, t])
            m.env.add(sum(m.sk[c, t, k] for k in m.K) == m.s[c, t] - lo * (1 - m.contact[c, t]))
            m.env.add(sum(m.gk[c, t, k] for k in m.K) == _moment(m, P, c, t))
            for k in m.K:
                _mccormick_piece(m, c, t, k, edges[k], edges[k + 1], g_max)
    _tie_pieces(m, P, edges)


def _moment(m: pyo.ConcreteModel, P: CtoProblem, c: int, t: int):  # noqa: N803
    """g = sum_f |b_f - a_f| fn_f (N m per unit of s): the factor of s in the torque."""
    return sum(float(P.facet_length[f]) * m.fn[c, f, t] for f in m.F)


def _moment_bound(P: CtoProblem) -> float:  # noqa: N803
    """The largest g: the longest facet times the normal force bound (N m)."""
    return float(np.max(P.facet_length)) * P.max_normal_force


def _mccormick_piece(m, c, t, k, lo: float, hi: float, g_max: float) -> None:
    y, s, g, w = m.y[c, t, k], m.sk[c, t, k], m.gk[c, t, k], m.wk[c, t, k]
    m.env.add(s >= lo * y)
    m.env.add(s <= hi * y)
    m.env.add(g <= g_max * y)
    m.env.add(w >= lo * g)
    m.env.add(w >= hi * g + g_max * s - hi * g_max * y)
    m.env.add(w <= hi * g)
    m.env.add(w <= lo * g + g_max * s - lo * g_max * y)


def add_log_envelope(m: pyo.ConcreteModel, P: CtoProblem,  # noqa: N803
                     edges: list[float]) -> None:
    """CT2's envelope with the piece of s encoded in binary (Misener, Thompson and Floudas
    2011, "logarithmic partitioning"): n = sum_j 2^j lam_j picks the piece
    [lo + a n, lo + a (n + 1)] of width a, s = lo + a n + ds with 0 <= ds <= a, and
    w = lo g + a sum_j 2^j (g lam_j) + dw, where g lam_j is exact (binary times bounded)
    and dw the McCormick envelope of g ds on [0, g_max] x [0, a]. Once the lam are
    integral this is the same relaxation as ``add_envelope``'s, with ceil(log2 K) binaries
    per finger and step instead of K. ``wk[c, t, 0]`` is the whole w (m.K = {0})."""
    pieces = len(edges) - 1
    lo, hi = edges[0], edges[-1]
    a = (hi - lo) / pieces
    bits = math.ceil(math.log2(pieces))
    g_max = _moment_bound(P)
    m.K = pyo.Set(initialize=range(1))
    m.J = pyo.Set(initialize=range(bits))
    m.lam = pyo.Var(m.C, m.S, m.J, domain=pyo.Binary)
    m.lam_g = pyo.Var(m.C, m.S, m.J, bounds=(0.0, g_max))  # g lam_j
    m.ds = pyo.Var(m.C, m.S, bounds=(0.0, a))
    m.dw = pyo.Var(m.C, m.S, bounds=(0.0, g_max * a))
    m.wk = pyo.Var(m.C, m.S, m.K, bounds=(0.0, g_max * hi))
    m.env = pyo.ConstraintList()
    for c in m.C:
        for t in m.S:
            lam, lam_g, on = m.lam, m.lam_g, m.contact[c, t]
            g = _moment(m, P, c, t)
            code = sum(2**j * lam[c, t, j] for j in m.J)
            m.env.add(code <= (pieces - 1) * on)  # a piece only in contact, and a real one
            m.env.add(m.ds[c, t] <= a * on)  # off contact s = lo, as add_envelope has it
            m.env.add(m.s[c, t] == lo + a * code + m.ds[c, t])
            for j in m.J:
                m.env.add(lam_g[c, t, j] <= g_max * lam[c, t, j])
                m.env.add(lam_g[c, t, j] <= g)
                m.env.add(lam_g[c, t, j] >= g - g_max * (1 - lam[c, t, j]))
            ds, dw = m.ds[c, t], m.dw[c, t]
            m.env.add(dw >= g_max * ds + a * g - a * g_max)
            m.env.add(dw <= g_max * ds)
            m.env.add(dw <= a * g)
            m.env.add(m.wk[c, t, 0] == lo * g + a * sum(2**j * lam_g[c, t, j] for j in m.J)
                      + dw)


def add_exact_from_boundary(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """CT2 made exact where s is known: w = s0 g along a sticking episode that goes on
    from the window's boundary (Sec. III-B.4: a finger in contact at t and t+1 keeps its
    point, so it is still at the boundary's s0).

    The envelope is exact only at its pieces' ends. Left to it, such a finger got a free
    torque of up to a piece's McCormick error at every step of the episode, which the
    schedule then leaned on and the exact polish could not remove: every failed polish of
    table-obstacles-03 and insert-slot-01 traced so far had its whole slack on such a
    chain (docs/design.md, "Exact torque from the boundary"). ``chain[c, t]`` is at
    least 1 while finger c has been in contact at every step from the boundary to t, and
    then sum_k wk = s0 g. No row bounds it from above: a chain of 1 only restricts, so
    after a break the solver is free to leave it at 0. A valid cut: the exact model has
    w = s g everywhere, so the one-piece model stays its relaxation."""
    if P.boundary is None or not P.options.exact_boundary_torque:
        return
    held = [c for c in m.C if P.boundary.facet[c] is not None]
    steps = list(m.S)
    m.chain = pyo.Var(held, steps, bounds=(0.0, 1.0))
    m.exact_chain = pyo.ConstraintList()
    g_max = _moment_bound(P)
    for c in held:
        s0 = float(P.boundary.s[c])
        for i, t in enumerate(steps):
            z = m.chain[c, t]
            before = m.chain[c, steps[i - 1]] if i else 1.0
            m.exact_chain.add(z >= before + m.contact[c, t] - 1)
            error = sum(m.wk[c, t, k] for k in m.K) - s0 * _moment(m, P, c, t)
            m.exact_chain.add(error <= g_max * (1 - z))
            m.exact_chain.add(-error <= g_max * (1 - z))


def _tie_pieces(m: pyo.ConcreteModel, P: CtoProblem, edges: list[float]) -> None:  # noqa: N803
    """While sticking, s does not move, so neither does its piece (removes symmetry)."""
    steps = list(m.S)
    for c in m.C:
        for t, u in zip(steps, steps[1:], strict=False):
            for k in m.K:
                m.env.add(m.y[c, u, k] >= m.y[c, t, k] + m.contact[c, u] - 1)
        if P.boundary is not None and P.boundary.facet[c] is not None:
            k0 = int(np.clip(np.searchsorted(edges, P.boundary.s[c]) - 1, 0, len(edges) - 2))
            m.env.add(m.y[c, steps[0], k0] >= m.contact[c, steps[0]])
