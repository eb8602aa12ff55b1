"""The final call's convex MIQP by outer approximation (paper Sec. IV-C's J).

HiGHS solves MILPs and convex QPs but not MIQPs. A MILP master whose squares are
epigraph variables bounded below by tangent (perspective) cuts gives a lower bound; with
its binaries fixed, a convex QP gives an upper bound; cuts at both points are added and
the loop repeats until the relative gap is at most ``options.mip_gap``, for at most
``oa_iterations`` masters of at most ``mip_node_limit`` nodes each. Every upper-bound
solution is kept in a pool, cheapest first, so that a cheapest schedule without exact
torques can give way to the next one.

Two ways to start: from constant grasps or a feasibility MILP (``outer_approximation``),
or from exact contacts known beforehand, the plan's own (``improve_known``, the whole
plan's cost of issue #16). The blocks of the whole plan's bound
(``vimiqp.contact.bound``) run the first for its lower bound alone.
"""

from __future__ import annotations

import logging
from contextlib import AbstractContextManager

import numpy as np
import pyomo.environ as pyo

from vimiqp.contact.convex import cost_value, solve_qp, time_left
from vimiqp.contact.cost import relative_gap
from vimiqp.contact.edits import (
    Snapshot,
    keep_tangent_cuts,
    keep_tangent_cuts_here,
    objective,
    pinned,
    pinned_here,
    restore_values,
    snapshot,
)
from vimiqp.contact.grasps import Grasp
from vimiqp.contact.handles import ModelHandles
from vimiqp.contact.polish import polish
from vimiqp.contact.problem import CtoProblem, KnownContacts
from vimiqp.solver import SolveOutcome, SolverSession

log = logging.getLogger(__name__)

# masters in a row that leave the bound where it was, after which a call that wants only
# the bound stops (``outer_approximation``'s ``stall``)
BOUND_STALL = 2
Pool = list[tuple[float, Snapshot]]  # (true J, solution) of schedules with a QP solution


def grasp_pinned(h: ModelHandles, grasp: Grasp) -> AbstractContextManager[None]:
    """The facet binaries T pinned to ``grasp`` at every step (restored on exit)."""
    held = dict(zip(h.model.C, grasp.facets, strict=True))
    keys = list(h.facet_binary.keys())
    return pinned([h.facet_binary[key] for key in keys],
                  [1.0 if key[1] == held[key[0]] else 0.0 for key in keys])


def outer_approximation(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                        deadline: float, grasps: tuple[Grasp, ...] = (),
                        stall: int | None = None) -> tuple[SolveOutcome, float | None, Pool]:
    """Convex MIQP by outer approximation: the best outcome, the lower bound, and every
    upper-bound solution found, cheapest first (the best is left loaded in the model).

    The constant grasps' QPs, or a feasibility MILP's, give the first upper bounds and
    cut points, so the first master is already tight (and an infeasible call is proved
    at the price of a feasibility solve); each master starts from the best so far.
    ``stall``: also stop once that many masters in a row left the bound where it was
    (``BOUND_STALL`` for a call that wants the bound alone, ``vimiqp.contact.bound``:
    node-limited masters can repeat one dual bound for every round, seen 15 times at
    60 s each)."""
    _first_cuts(h, P)
    binaries = h.free_binaries()
    pool = _grasp_pool(h, P, session, deadline, grasps, binaries)
    if not pool:
        first = _feasible_schedule(h, session, deadline)
        if not first.has_solution:
            return first, None, []
        _add_to_pool(pool, *_upper_bound(h, P, session, deadline, binaries))
    bound = _master_loop(h, P, session, deadline, binaries, pool, P.options.oa_iterations,
                         stall)
    return _best(h, pool, bound)


def improve_known(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                  deadline: float, known: KnownContacts
                  ) -> tuple[SolveOutcome, float | None, Pool]:
    """The cost call started from exact contacts known beforehand (the plan's own).

    Upper bound: with their facets and contact points pinned, a feasibility MILP (the
    free fingers' pieces) gives a point, and the exact-torque polish from it (the exact
    QP at those contact points, then the cost descent over them) a cheaper exact one.
    Lower bound: ``plan_cost_rounds`` masters over every schedule (none by default: on
    the whole plan HiGHS's MILP root alone took 284 s, 53 steps of the unpeg,
    docs/performance.md); a master's schedule replaces the known one only if its polish
    is exact and cheaper. Returns as ``outer_approximation``; the pool holds exact
    solutions only."""
    _first_cuts(h, P)
    with _known_pinned(h, P, known):
        first = _feasible_schedule(h, session, deadline)
    if not first.has_solution or not polish(h, P, session, deadline):
        log.debug("cost from known contacts: they do not solve this model (%s)", first.status)
        return SolveOutcome("work_limit", None, None, 0.0), None, []
    exact: Pool = [(cost_value(h), snapshot(h))]
    keep_tangent_cuts_here(h)
    pool = list(exact)
    bound = _master_loop(h, P, session, deadline, h.free_binaries(), pool,
                         P.options.plan_cost_rounds)
    for value, values in pool:  # cheaper than the exact best: polish, keep if still cheaper
        if value >= exact[0][0]:
            break
        restore_values(h, values)
        if polish(h, P, session, deadline) and cost_value(h) < exact[0][0]:
            exact.insert(0, (cost_value(h), snapshot(h)))
    return _best(h, exact, bound)


def _known_pinned(h: ModelHandles, P: CtoProblem, known: KnownContacts  # noqa: N803
                  ) -> AbstractContextManager[None]:
    """The facet binaries T[c, f, t] and the contact points s[c, t] of touching fingers
    pinned to ``known`` (restored on exit)."""
    first = P.first_step
    facets = list(h.facet_binary.keys())
    points = [(c, t) for c in h.model.C for t in h.model.S
              if known.facets[c][t - first] is not None]
    variables = [h.facet_binary[k] for k in facets] + [h.contact_point[i] for i in points]
    values = [1.0 if k[1] == known.facets[k[0]][k[2] - first] else 0.0 for k in facets] + \
        [known.s[c][t - first] for c, t in points]
    return pinned(variables, values)


def _first_cuts(h: ModelHandles, P: CtoProblem) -> None:  # noqa: N803
    """Tangent cuts of every square at +-1 (forces, N) or +-10 (accelerations, m/s^2):
    the masters' epigraphs are bounded from the start."""
    cost = h.the_cost()
    scale = np.array([1.0 if cost.weight[i] == P.options.weight_force else 10.0
                      for i in h.model.Q])
    for sign in (-1.0, 1.0):
        keep_tangent_cuts(h, sign * scale)


def _best(h: ModelHandles, pool: Pool, bound: float | None
          ) -> tuple[SolveOutcome, float | None, Pool]:
    """The pool's cheapest solution, loaded, as the call's outcome (and the masters'
    bound, which holds whether or not any upper bound was found)."""
    if not pool:  # schedules, but no QP solved within its budgets: no upper bound
        return SolveOutcome("work_limit", None, None, 0.0), bound, []
    restore_values(h, pool[0][1])
    return SolveOutcome("feasible", pool[0][0], bound, 0.0), bound, pool


def _master_loop(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                 deadline: float, binaries: list[pyo.Var], pool: Pool, rounds: int,
                 stall: int | None = None) -> float | None:
    """Masters and upper bounds until the gap is at most ``mip_gap``, ``rounds`` masters
    at most, and (with ``stall``) until that many masters in a row raised the bound by
    less than ``mip_gap`` of it; the best lower bound (None: no master ran; ``pool``
    grows in place)."""
    bound = None
    stalled = 0
    for _ in range(rounds):
        if pool:
            restore_values(h, pool[0][1])
        master = session.solve(time_left(deadline), rel_gap=1e-5, warm_start=bool(pool))
        if not master.has_solution:
            break
        before = bound
        if master.bound is not None:  # a master stopped by its node limit still has a dual bound
            bound = master.bound if bound is None else max(bound, master.bound)
        stalled = stalled + 1 if _stalled(before, bound, P.options.mip_gap) else 0
        keep_tangent_cuts_here(h)
        _add_to_pool(pool, *_upper_bound(h, P, session, deadline, binaries))
        gap = relative_gap(pool[0][0], bound) if pool else None
        log.debug("outer approximation: master %s in %.2f s, bound %s, best %s, gap %s",
                  master.status, master.seconds, bound, pool[0][0] if pool else None, gap)
        converged = gap is not None and gap <= P.options.mip_gap
        if converged or (stall is not None and stalled >= stall):
            break
    return bound


def _stalled(before: float | None, after: float | None, gap: float) -> bool:
    """Whether a master left the bound where it was (within ``gap`` of it, relative)."""
    if before is None or after is None:
        return False
    return after - before <= gap * max(abs(before), 1e-6)


def _add_to_pool(pool: Pool, value: float, values: Snapshot | None) -> None:
    if values is not None:
        pool.append((value, values))
        pool.sort(key=lambda entry: entry[0])


def _grasp_pool(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                deadline: float,
                grasps: tuple[Grasp, ...], binaries: list[pyo.Var]) -> Pool:
    """The QP solutions of the constant grasps that have a schedule, cheapest first:
    upper bounds, and cuts, before the first master."""
    pool: Pool = []
    for grasp in grasps:
        # HiGHS's QP solver can stall on one grasp (seen: 20 s without progress on a
        # squeeze); its iteration limit (solver.HIGHS_OPTIONS) stops it, not the clock.
        with grasp_pinned(h, grasp):
            if not _feasible_schedule(h, session, deadline).has_solution:
                continue
            value, values = _upper_bound(h, P, session, deadline, binaries)
        log.debug("grasp %s: J %.6g", grasp.facets, value)
        _add_to_pool(pool, value, values)
    return pool


def _feasible_schedule(h: ModelHandles, session: SolverSession, deadline: float
                       ) -> SolveOutcome:
    """Solve the model for feasibility only (the cost switched off)."""
    with objective(h, 0.0):
        return session.solve(time_left(deadline), rel_gap=1.0)


def _upper_bound(h: ModelHandles, P: CtoProblem, session: SolverSession,  # noqa: N803
                 deadline: float, binaries: list[pyo.Var]) -> tuple[float, Snapshot | None]:
    """With the loaded schedule fixed, the convex QP: its true J and a snapshot of its
    solution (inf, None without one); tangent cuts are added at its point."""
    with pinned_here(binaries, integral=True):
        if not solve_qp(h, session, deadline, P.options.qp_by_cutting_planes).has_solution:
            return np.inf, None
        keep_tangent_cuts_here(h)
        return cost_value(h), snapshot(h)
