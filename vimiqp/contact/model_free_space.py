"""The free-space builders of the contact model (paper CT4), with our extension to the
fingers' moves between knots: both ends of a finger's move in one convex piece of the
world's free space, and outside the moving object at both ends and, while it turns, at
enough points in between. Split from ``vimiqp.contact.model`` (same conventions: the
finger's position is (px, py) in the world frame, metres).
"""

from __future__ import annotations

import math

import numpy as np
import pyomo.environ as pyo

from vimiqp.contact.freespace import HalfPlanes
from vimiqp.contact.problem import CtoProblem
from vimiqp.geometry.polygons import rotation


def add_free_space(m: pyo.ConcreteModel, P: CtoProblem) -> None:  # noqa: N803
    """CT4: H(c, r, t) = 1 => p_c(t) and p_c(t+1) in region r (big-M from real bounds).

    World pieces keep a finger's move between steps inside one convex piece of the
    environment's free space; object pieces keep it outside the moving object."""
    def world(j: int, t: int) -> HalfPlanes:
        return P.world_pieces[j]

    _add_piece_family(m, P, "world", len(P.world_pieces), world)
    _add_piece_family(m, P, "object", len(P.object_pieces), P.object_piece_at)


def _add_piece_family(m: pyo.ConcreteModel, P: CtoProblem, name: str, count: int,  # noqa: N803
                      piece_at) -> None:
    steps = list(m.S)
    moves = [(t, t + 1) for t in steps]  # the move ending at T-1 has no successor
    if P.boundary is not None:
        moves.insert(0, (steps[0] - 1, steps[0]))
    last = len(P.poses) - 1
    cons = pyo.ConstraintList()
    setattr(m, f"{name}_cons", cons)
    if count == 1:
        for c in m.C:
            for t in steps:
                inside(cons, m, P, c, t, piece_at(0, t), None)
        return
    H = pyo.Var(m.C, range(count), range(len(moves)), domain=pyo.Binary)  # noqa: N806
    setattr(m, f"{name}_H", H)
    for c in m.C:
        for i, (t, u) in enumerate(moves):
            allowed: list[int] | range = range(count)
            if t < steps[0]:
                p0 = P.boundary.positions[c]  # type: ignore[union-attr]
                allowed = [j for j in range(count) if contains(piece_at(j, t), p0)]
            for j in range(count):
                if j not in allowed:
                    H[c, j, i].fix(0)
                    continue
                if t >= steps[0]:
                    inside(cons, m, P, c, t, piece_at(j, t), H[c, j, i])
                if u <= last:
                    inside(cons, m, P, c, u, piece_at(j, u), H[c, j, i])
                if name == "object" and u <= last and (c, t) in P.swept_moves:
                    _add_sweep(cons, m, P, c, (t, u), j, H[c, j, i])
            cons.add(sum(H[c, j, i] for j in range(count)) == 1)


SWEEP_DEPTH = 5e-5  # m: how far a finger's straight move may dip into the turning object


def sweep_samples(P: CtoProblem, t: int, u: int) -> int:  # noqa: N803
    """Intervals of the move t -> u at whose inner points a finger's straight path is
    kept outside the object (0 when the object does not turn: its body-frame path is
    then straight, and the two ends suffice).

    In the body frame the finger's path is curved when the object turns by dtheta: with
    r(s) the finger's position relative to the body origin, the half-plane function
    f(s) = (R(theta(s)) a) . r(s) - b has |f''| <= dtheta^2 |r| + 2 |dtheta| |r'|, and
    between samples h apart the path dips at most h^2 max|f''| / 8 past them. Both |r|
    and |r'| are bounded by the finger's box, so that dip is at most SWEEP_DEPTH."""
    turn = abs(float(P.poses[u, 2] - P.poses[t, 2]))
    if turn < 1e-12:
        return 0
    xmin, ymin, xmax, ymax = P.bounds
    diag = float(np.hypot(xmax - xmin, ymax - ymin))
    travel = diag + float(np.hypot(*(P.poses[u, :2] - P.poses[t, :2])))
    curvature = turn * turn * diag + 2 * turn * travel
    return max(2, math.ceil(math.sqrt(curvature / (8 * SWEEP_DEPTH))))


def _add_sweep(cons, m, P: CtoProblem, c: int, move: tuple[int, int], j: int,  # noqa: N803
               switch) -> None:
    """Paper CT4 between knots (our addition): an idle finger moving straight from p(t)
    to p(u) stays in object piece j while the object turns, at the inner sample points
    of ``sweep_samples``, the pose (x, y, theta) interpolated linearly as `verify` does."""
    t, u = move
    n = sweep_samples(P, t, u)
    if n == 0:
        return
    if t >= P.first_step:
        start: tuple = (m.px[c, t], m.py[c, t])
        was_touching: object = m.contact[c, t]
    else:  # the move from the fixed step before the window
        assert P.boundary is not None
        start = tuple(float(v) for v in P.boundary.positions[c])
        was_touching = float(P.boundary.facet[c] is not None)
    # Only a finger idle at both ends moves straight in the world frame; one in contact at
    # either end moves straight in the object's frame (plan-format rule 3), which the
    # piece at both ends already keeps outside. ``touching`` frees the rows then.
    touching = was_touching + m.contact[c, u]
    corners = box_corners(P)
    hp = P.object_pieces[j]
    for k in range(1, n):
        s = k / n
        x, y, theta = (1 - s) * P.poses[t] + s * P.poses[u]
        A = hp.A @ rotation(theta).T  # noqa: N806
        for row, rhs in zip(A, hp.b + A @ np.array([x, y]), strict=True):
            big = float(np.max(corners @ row) - rhs)
            if big > 0:  # else the whole finger box satisfies the row
                lhs = (1 - s) * (row[0] * start[0] + row[1] * start[1]) \
                    + s * (row[0] * m.px[c, u] + row[1] * m.py[c, u])
                cons.add(lhs <= rhs + big * (1 - switch + touching))


def box_corners(P: CtoProblem) -> np.ndarray:  # noqa: N803
    """The four corners (4 x 2, m) of the fingers' position box: big-Ms are taken over it."""
    xmin, ymin, xmax, ymax = P.bounds
    return np.array([[xmin, ymin], [xmin, ymax], [xmax, ymin], [xmax, ymax]])


def contains(hp: HalfPlanes, point: np.ndarray, tol: float = 1e-6) -> bool:
    return bool(np.all(hp.A @ point - hp.b <= tol))


def inside(cons, m, P, c, t, hp: HalfPlanes, switch) -> None:
    """A p <= b, relaxed by the smallest big-M that frees it anywhere in the bounds."""
    corners = box_corners(P)
    bigs = corners @ hp.A.T - hp.b  # each row's largest excess over the box
    # Python floats, not numpy scalars: a numpy scalar times a Pyomo variable goes through
    # numpy's ufunc dispatch, which took most of this function's time.
    for (a, b), rhs, excess in zip(hp.A.tolist(), hp.b.tolist(), bigs.max(axis=0).tolist(),
                                   strict=True):
        lhs = a * m.px[c, t] + b * m.py[c, t]
        if switch is None:
            cons.add(lhs <= rhs)
            continue
        big = excess
        if big > 0:
            cons.add(lhs <= rhs + big * (1 - switch))


CHECK_POINTS = 64  # inner points at which a solved move is checked


def cut_moves(P: CtoProblem, positions: np.ndarray, facets: np.ndarray  # noqa: N803
              ) -> frozenset[tuple[int, int]]:
    """The (finger, t) whose idle straight move t -> t+1 of a solution (positions C x W x
    2, facets C x W, -1 off contact) dips more than SWEEP_DEPTH into the turning object,
    checked at CHECK_POINTS inner points: a point is outside the object when it lies in
    one of the object pieces (they cover the plane outside it)."""
    cut = set()
    first = P.first_step
    for c in range(P.fingers):
        for t in range(first - 1 if P.boundary is not None else first, len(P.poses) - 1):
            if t >= first:
                p0, idle0 = positions[c, t - first], facets[c, t - first] < 0
            else:
                assert P.boundary is not None
                p0, idle0 = P.boundary.positions[c], P.boundary.facet[c] is None
            if not idle0 or facets[c, t + 1 - first] >= 0 or sweep_samples(P, t, t + 1) == 0:
                continue
            if _worst_depth(P, t, p0, positions[c, t + 1 - first]) > SWEEP_DEPTH:
                cut.add((c, t))
    return frozenset(cut)


def _worst_depth(P: CtoProblem, t: int, p0: np.ndarray, p1: np.ndarray) -> float:  # noqa: N803
    """How deep (m) the straight path p0 -> p1 gets into the object moving from step t to
    t+1: at each point the smallest, over the pieces, of its worst row violation."""
    worst = 0.0
    for k in range(1, CHECK_POINTS + 1):
        s = k / (CHECK_POINTS + 1)
        x, y, theta = (1 - s) * P.poses[t] + s * P.poses[t + 1]
        point = (1 - s) * np.asarray(p0) + s * np.asarray(p1)
        body = rotation(theta).T @ (point - (x, y))
        depth = min(float(np.max(hp.A @ body - hp.b)) for hp in P.object_pieces)
        worst = max(worst, depth)
    return worst
