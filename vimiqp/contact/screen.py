"""The quasi-static screen of a sampled motion's knots (issue #17, item 2).

Before a motion goes to the contact optimisation (paper Sec. IV-C), each of its knots is
checked alone: can *some* placement of the fingers on the facets they reach, with the
environment contacts the pose touches, balance the knot's load within the friction cones
and the force bound? The load is that of the contact model's CT1-CT2 (paper Eq. 1-2 as
``vimiqp.contact.model.add_dynamics`` writes them): the forces must sum to m (a - g) and
their torques about the centre of mass to I alpha, with a and alpha the backward second
differences of the motion's poses at the step ``dt`` (``contact.kinematics``, at rest
before step 0). A knot that fails proves that the contact level must reject the motion.

**A necessary condition, a relaxation of the contact level.** The screen's LP at a knot
contains every solution that the contact model could have at that step, so it never
rejects a motion the contact level would accept:

- the forces the contact model allows are all there: each finger anywhere on any facet
  (the whole facet within ``facet_margin`` of its ends, as the model's ``s`` bounds), cut to
  the finger's workspace when ``fingers.workspace`` (or ``robot``) is set, with its force in
  the facet's Coulomb cone (``friction.finger``) and its normal component at most
  ``max_force / sqrt(1 + mu^2)`` (the model's ``fn`` bound); the environment contacts the
  contact model detects at that knot (``detect_contacts`` on the same poses, within
  ``contact_tolerance``), a sliding one with the single cone edge that opposes its slip;
  in the traversal plane the table's friction at the same support points (a sliding point's
  force fixed, a sticking one's in the same inscribed octagon);
- the finger position times the force is bilinear; it is made exact as a linear program
  the way ``contact.holding`` does: a force f at the point a + s (b - a) of a facet segment
  has the moment of (1 - s) f at a plus s f at b, so each reachable facet segment gets one
  cone force at each end, their normal components counted against the finger's bound
  (exact for one finger on one segment; a finger's force spread over several facets is the
  relaxation);
- nothing else of the contact model is kept: not the sticking and continuity between
  steps, the free-space clearance of the fingers, their speed, separation or order, the
  single facet per finger, the envelope; and the balances are met within tolerances
  (``FORCE_TOLERANCE``, ``TORQUE_TOLERANCE``) looser than those of a kept window.

Frames and units: world frame, metres, newtons, seconds; torques (N m) about the centre of
mass. Only a proven-infeasible LP fails a knot (any other solver outcome passes it).
Solved with ``scipy.optimize.linprog`` (HiGHS's dual simplex inside scipy) on numpy
arrays: a knot costs about a millisecond, a contact call 0.1-3 s.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog
from shapely.geometry.base import BaseGeometry

from vimiqp.constants import GRAVITY
from vimiqp.contact.environment import EnvContact, GroundContact, detect_contacts, ground_contacts
from vimiqp.contact.holding import Wrench, finger_wrenches
from vimiqp.contact.kinematics import object_kinematics
from vimiqp.geometry.collision import free_space
from vimiqp.options import PlannerOptions
from vimiqp.scenario import Environment, Scenario

FORCE_TOLERANCE = 1e-5  # of m 9.81 (N): the force balance met this closely
TORQUE_TOLERANCE = 1e-5  # of m 9.81 R (N m); a kept window keeps 1e-6 of m g R
BOUND_MARGIN = 1e-4  # relative slack on each finger's force bound (the LP's tolerances)
CLEARANCE_SLACK = 1e-6  # m: the finger's free space grown back by this much
OCTAGON = np.cos(np.pi / 8)  # the contact model's inscribed octagon for table friction


@dataclass(frozen=True)
class KnotLoad:
    """What the forces must supply at one knot: ``force`` m (a - g) (N, world frame) and
    ``torque`` I alpha (N m, about the centre of mass at ``com``, world frame, m)."""

    com: tuple[float, float]
    force: tuple[float, float]
    torque: float

    def without_inertia(self, scenario: Scenario) -> KnotLoad:
        """The same knot with a = 0 and alpha = 0: -m g and no torque."""
        m = scenario.object.mass
        return KnotLoad(self.com, (-m * scenario.gravity[0], -m * scenario.gravity[1]), 0.0)


@dataclass(frozen=True)
class Screening:
    """The screen's verdict on a motion. ``passed`` unless a knot's LP was proven
    infeasible; then ``failed_step`` is that knot's index in the poses screened and
    ``inertial`` says whether it balances without its inertial load (a = 0, alpha = 0,
    the same contacts, a sliding one still sliding), so that a slower motion along the
    same path might pass. ``knots`` is the number of LPs solved."""

    passed: bool
    knots: int
    failed_step: int | None = None
    inertial: bool = False


def screen_motion(scenario: Scenario, poses: np.ndarray, first: int,
                  options: PlannerOptions) -> Screening:
    """Screen the knots ``first..`` of ``poses`` (T x 3: x, y, theta; m, rad, world frame,
    ``options.dt`` apart, the earlier poses those before them on the trajectory: at least
    two when the trajectory has them, so that the differences are the contact level's).
    Stops at the first knot that fails; a knot whose pose and load equal the previous
    knot's is not solved again."""
    poses = np.asarray(poses, dtype=float)
    kin = object_kinematics(poses, scenario.object.com, options.dt)
    env = detect_contacts(scenario, poses, options.dt, options.contact_tolerance,
                          options.slip_speed)
    ground = ground_contacts(scenario, poses, options.dt, options.slip_speed)
    shape = scenario.object
    solved = 0
    previous = b""
    for t in range(first, len(poses)):
        # poses t-2..t fix the knot's load and its contacts: a rest repeats its LP
        key = poses[t - 2:t + 1].tobytes() if t >= 2 else b""
        if key and key == previous:
            continue
        previous = key
        load = KnotLoad(tuple(kin.com[t]), tuple(shape.mass * (kin.acceleration[t]
                                                                - np.asarray(scenario.gravity))),
                        shape.inertia * float(kin.angular_acceleration[t]))
        here = [c for c in env if c.step == t]
        table = [g for g in ground if g.step == t]
        solved += 1
        if balances(scenario, poses[t], load, here, table, options):
            continue
        # Would a slower motion along the same path do? Its accelerations shrink, its
        # slip directions (and the table's sliding friction) stay: the same contacts.
        solved += 1
        inertial = balances(scenario, poses[t], load.without_inertia(scenario), here, table,
                            options)
        return Screening(False, solved, t, inertial)
    return Screening(True, solved)


MAX_ASSIGNMENTS = 100  # facet choices tried at one knot; beyond it the hull LP decides


def balances(scenario: Scenario, pose: np.ndarray, load: KnotLoad,
             env: list[EnvContact], ground: list[GroundContact],
             options: PlannerOptions) -> bool:
    """Whether some placement of the fingers balances ``load`` at one knot (module doc):
    False only when every choice of one facet segment per finger is proven infeasible.
    ``pose`` (x, y, theta), ``env`` and ``ground`` the knot's contacts.

    First one LP with every finger on every reachable segment at once (the convex hull of
    the choices): infeasible, the knot fails; a solution with each finger on one segment,
    it passes. Otherwise each choice of one segment per finger is an LP of its own, the
    segments the hull's solution loads most first, until one is feasible."""
    fingers = _finger_segments(scenario, pose, options)
    bound = _finger_bound(scenario)
    lp = _KnotLp(scenario, load, env, ground)
    weights = lp.solve([(segments, bound) for segments in fingers])
    if weights is None:
        return False
    used = [_loaded(w) for w in weights]
    if all(len(u) <= 1 for u in used):
        return True
    for choice in _choices(fingers, used, scenario.fingers.limits.workspaces is None):
        groups = [([fingers[c][k]], bound) for c, k in enumerate(choice) if k is not None]
        if lp.solve(groups) is not None:
            return True
    return False


Segment = tuple[Wrench, Wrench]  # a reachable piece of a facet: its two ends' cones


def _finger_segments(scenario: Scenario, pose: np.ndarray,
                     options: PlannerOptions) -> list[list[Segment]]:
    """Each finger's reachable facet segments (all fingers the same without workspaces):
    the facets within ``facet_margin`` of their ends, where a finger fits in the free
    space (``finger_clearance``) and, with workspaces, inside the finger's own."""
    p = np.asarray(pose, dtype=float)
    f = scenario.fingers
    free = finger_clearance(scenario.environment, options.finger_radius)
    if f.limits.workspaces is None:
        shared = _pairs(finger_wrenches(scenario, p, margin=options.facet_margin, within=free))
        return [shared] * f.count
    return [_pairs(finger_wrenches(scenario, p, w, margin=options.facet_margin, within=free))
            for w in f.limits.workspaces]


@functools.lru_cache(maxsize=8)
def finger_clearance(environment: Environment, finger_radius: float) -> BaseGeometry:
    """Where a finger's centre can be (world frame, m): the free space eroded by the finger
    radius, as the contact model's world pieces (``contact.freespace.world_pieces``), grown
    back by CLEARANCE_SLACK so that the solver's tolerances never make it tighter."""
    eroded = free_space(environment).buffer(-finger_radius, join_style="mitre")
    return eroded.buffer(CLEARANCE_SLACK)


def _pairs(wrenches: list[Wrench]) -> list[Segment]:
    return [(wrenches[k], wrenches[k + 1]) for k in range(0, len(wrenches), 2)]


def _finger_bound(scenario: Scenario) -> float:
    """The contact model's bound on a finger's normal force (N): max_force / sqrt(1 + mu^2)
    (``fn``; the cone then keeps the norm within max_force), with BOUND_MARGIN."""
    mu = scenario.friction.finger
    return scenario.fingers.max_force / math.sqrt(1 + mu * mu) * (1 + BOUND_MARGIN)


def _loaded(weights: np.ndarray) -> list[int]:
    """The segments a finger's hull solution loads (normal force above 1e-9 N), most first."""
    load = weights.reshape(-1, 4).sum(axis=1)
    return [int(k) for k in np.argsort(-load, kind="stable") if load[k] > 1e-9]


def _choices(fingers: list[list[Segment]], used: list[list[int]],
             interchangeable: bool) -> list[tuple[int | None, ...]]:
    """Every choice of one segment per finger (None for a finger that reaches none), the
    hull's most loaded segments first; as multisets when the fingers are interchangeable.
    Empty (nothing more to try: the hull LP decides) beyond MAX_ASSIGNMENTS."""
    choices: list[tuple[int | None, ...]] = [()]
    for c, segments in enumerate(fingers):
        order: list[int | None] = [*used[c], *(k for k in range(len(segments))
                                               if k not in used[c])]
        choices = [(*done, k) for done in choices for k in (order or [None])]
        if len(choices) > MAX_ASSIGNMENTS * len(fingers) ** 2:
            return []
    if interchangeable:  # the same segments for every finger: a choice is a multiset
        seen: set[tuple[int, ...]] = set()
        unique = []
        for choice in choices:
            key = tuple(sorted(k for k in choice if k is not None))
            if key not in seen:
                seen.add(key)
                unique.append(choice)
        choices = unique
    return choices if len(choices) <= MAX_ASSIGNMENTS else []


class _KnotLp:
    """The balance LP of one knot, for any grouping of finger segments (module doc)."""

    def __init__(self, scenario: Scenario, load: KnotLoad, env: list[EnvContact],
                 ground: list[GroundContact]) -> None:
        self.com = np.asarray(load.com)
        self.tol = _tolerances(scenario)
        self.target = np.array([load.force[0], load.force[1], load.torque])
        self.fixed: list[tuple[float, float, float]] = []
        for g in ground:
            if g.fixed_force is not None:
                self.target -= _column(g.point, g.fixed_force, self.com)
        self.env = [_column(c.point, ray, self.com) for c in env for ray in c.rays]
        self.free = [g for g in ground if g.fixed_force is None]
        self.table = [col for g in self.free for col in _table_columns(g, self.com)]

    def solve(self, groups: list[tuple[list[Segment], float]]) -> list[np.ndarray] | None:
        """Each group's cone weights (4 per segment: end a's two rays, end b's), or None
        when the LP is proven infeasible. Every group's normal components share its bound."""
        columns: list[tuple[float, float, float]] = []
        sizes = []
        for segments, _ in groups:
            for ends in segments:
                columns += [_column(w.point, ray, self.com) for w in ends for ray in w.rays]
            sizes.append(4 * len(segments))
        fingers = len(columns)
        columns += self.env
        cones = len(columns)
        columns += self.table
        n = len(columns)
        if n == 0:
            return [] if bool(np.all(np.abs(self.target) <= self.tol)) else None
        balance = np.asarray(columns, dtype=float).T  # 3 x n
        rows = [balance, -balance]
        rhs = [self.target + self.tol, self.tol - self.target]
        start = 0
        for size, (_, bound) in zip(sizes, groups, strict=True):
            row = np.zeros((1, n))
            row[0, start:start + size] = 1.0  # every ray has a unit normal component
            rows.append(row)
            rhs.append(np.array([bound]))
            start += size
        rows, rhs = _octagons(self.free, cones, n, rows, rhs)
        bounds = [(0.0, None)] * cones + [(-g.bound, g.bound) for g in self.free for _ in (0, 1)]
        # the least finger force: a vertex with few loaded segments, so that the hull's
        # solution is more often one segment per finger already
        cost = np.zeros(n)
        cost[:fingers] = 1.0
        result = linprog(cost, A_ub=np.vstack(rows), b_ub=np.concatenate(rhs),
                         bounds=bounds, method="highs")
        if result.status == 2:  # proven infeasible; anything else passes
            return None
        x = result.x if result.x is not None else np.zeros(n)
        out, start = [], 0
        for size in sizes:
            out.append(np.asarray(x[start:start + size]))
            start += size
        assert start == fingers
        return out


def _table_columns(g: GroundContact, com: np.ndarray) -> list[tuple[float, float, float]]:
    """gx and gy of a free table force at its support point."""
    arm = np.subtract(g.point, com)
    return [(1.0, 0.0, -float(arm[1])), (0.0, 1.0, float(arm[0]))]


def _octagons(free: list[GroundContact], first: int, n: int, rows: list[np.ndarray],
              rhs: list[np.ndarray]) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The contact model's inscribed octagon on each free table force (traversal)."""
    if not free:
        return rows, rhs
    angles = np.arange(8) * np.pi / 4
    directions = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    for k, g in enumerate(free):
        block = np.zeros((8, n))
        block[:, first + 2 * k:first + 2 * k + 2] = directions
        rows.append(block)
        rhs.append(np.full(8, OCTAGON * g.bound))
    return rows, rhs


def _column(point: tuple[float, float], ray: tuple[float, float],
            com: np.ndarray) -> tuple[float, float, float]:
    """Force and torque about ``com`` of a unit weight on ``ray`` applied at ``point``."""
    arm = np.subtract(point, com)
    return (float(ray[0]), float(ray[1]), float(arm[0] * ray[1] - arm[1] * ray[0]))


def _tolerances(scenario: Scenario) -> np.ndarray:
    """|residual| allowed on (force x, force y, torque): N, N, N m."""
    weight = scenario.object.mass * GRAVITY
    return np.array([FORCE_TOLERANCE * weight, FORCE_TOLERANCE * weight,
                     TORQUE_TOLERANCE * weight * scenario.object.radius])
