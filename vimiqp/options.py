"""Planner options: one frozen, validated object.

The keys of a scenario's ``planner:`` block map onto the first fields; the
others are tuning knobs with defaults chosen by measurement (docs/design.md).
Angles here are radians; lengths metres; times seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Any

from vimiqp.errors import OptionsError

# Upper bounds of the scenario's planner block (docs/scenario-format.md, "Limits"): far
# beyond any useful value, low enough that no value can exhaust memory or overflow.
MAX_SLICES = 360
MAX_SAMPLES = 1000
MAX_MCCORMICK_SEGMENTS = 100
MAX_SEED = 2**32 - 1
MAX_PLAN_COST_ROUNDS = 1000
MAX_DT = 10.0  # seconds
MAX_TIME_LIMIT = 1e6  # seconds (11.6 days)
MAX_CONTACT_DISTANCE = 1e-4  # m: a force acts only where bodies are this close
MAX_TORQUE_RESIDUAL = 1e-6  # of m g R: the torque balance every accepted window keeps
ENVELOPE_ENCODINGS = ("pieces", "log")  # how the McCormick envelope's piece is chosen

# Every field's range, checked on construction (``PlannerOptions.__post_init__``).
WHOLE_RANGES: dict[str, tuple[int, int]] = {
    "slices": (1, MAX_SLICES), "max_samples": (1, MAX_SAMPLES),
    "mccormick_segments": (1, MAX_MCCORMICK_SEGMENTS), "seed": (0, MAX_SEED),
    "coarse_segments": (1, MAX_MCCORMICK_SEGMENTS), "polish_rounds": (0, 100),
    "grasp_candidates": (0, 1000), "grasp_min_steps": (1, 10**6), "oa_iterations": (1, 1000),
    "plan_cost_rounds": (0, MAX_PLAN_COST_ROUNDS), "plan_cost_bound_steps": (0, 1000),
    "window": (0, 1000), "wide_window": (0, 1000), "dwell_steps": (0, 1000),
    "chunk_steps": (1, 1000), "mip_node_limit": (1, 10**9), "sweep_rounds": (0, 100),
    "screen_retimes": (0, 5), "envelope_refinements": (0, 100),
    "edge_rejections": (0, MAX_SAMPLES), "edge_resamples": (0, MAX_SAMPLES),
    "arrival_regrasps": (0, MAX_SAMPLES)}
POSITIVE = ("dt", "time_limit", "mip_gap", "max_step_translation", "max_step_rotation",
            "contact_tolerance", "slip_speed", "torque_tolerance", "time_scale")
NON_NEGATIVE = ("touch_tolerance", "contact_snap", "finger_radius", "p_inside", "p_edge",
                "facet_margin", "finger_reach", "weight_force", "weight_acceleration",
                "weight_margin")
FLAGS = ("pivot_samples", "pivot_first", "goal_first", "land_samples", "ground_samples",
         "every_proposal", "exact_polish", "incremental", "finger_sweeps", "screen_knots",
         "qp_by_cutting_planes", "plan_cost", "whole_motion_retry", "resample_deterministic",
         "exact_boundary_torque", "table_rests")
MAX_TIME_SCALE = 64.0  # a motion's knots per leg at most this many times the paced number

@dataclass(frozen=True)
class PlannerOptions:
    """Every option of the planner, validated on construction."""

    # --- the scenario file's planner block (vimiqp.scenario/1) ---
    slices: int = 7
    slice_range: tuple[float, float] = (-math.pi / 2, math.pi / 2)
    dt: float = 0.1
    max_samples: int = 20
    # contact-level rejections after which an edge is given up (0: none; search/forward.py):
    # 4 solved 49 of the 60 paper runs (seeds 0-9, 60 s), 0 43 and 8 44, in one batch
    edge_rejections: int = 4
    # times an edge whose random motion led to a dead region goes on with its next
    # samples (0: never; search/forward.py): 2 solved 8 of the peg's 10 seeds at 150 s,
    # 0 4 (one batch; at 60 s the paper tasks gave 44 vs 46 of 60, at the clock's edge)
    edge_resamples: int = 2
    # a backtracked deterministic motion's edge goes on with its next kind of motion, not
    # only a random one's (search/forward.py, docs/design.md "Edges resampled")
    resample_deterministic: bool = False
    # times a backtracked region's arriving motion is solved again with its last grasp
    # forbidden, before the region is given up (0: never; search/reentry.py, regrasp).
    # 1 solved 29 of the 40 suite tasks against 27, and as many paper runs (seeds 0-9,
    # 60 s, one batch; docs/performance.md, "Arrival regrasps on by default")
    arrival_regrasps: int = 1
    mccormick_segments: int = 12
    # how the envelope's piece is chosen (contact/model_envelope.py): "pieces", one
    # binary per piece (locally ideal), or "log", ceil(log2 pieces) binaries encoding it
    # (equal pieces only; the same relaxation once the binaries are integral)
    envelope_encoding: str = "pieces"
    seed: int = 0
    time_limit: float = 120.0
    # --- solver ---
    solver: str = "highs"
    mip_gap: float = 1e-3  # relative gap of the final (cost) contact optimisation
    # --- geometry tolerances (metres) ---
    touch_tolerance: float = 1e-6  # a pose touching the environment is in C-free
    contact_tolerance: float = 1e-4  # object/environment distance that counts as contact
    contact_snap: float = 2e-3  # knots this close to a surface are moved onto it
    finger_radius: float = 2e-3  # fingers keep this clearance from walls
    # --- motion level ---
    max_step_translation: float = 0.1  # metres the object may move in one step
    max_step_rotation: float = math.radians(20.0)  # radians it may turn in one step
    pivot_samples: bool = True  # also try turning about a touching corner (tries 2-3)
    pivot_first: bool = True  # sagittal: a resting object's turn tries the pivot first
    goal_first: bool = True  # into the goal's region: tries that see the goal go first
    land_samples: bool = True  # sagittal: also set an unsupported object down (proposals.py)
    ground_samples: bool = False  # sagittal: from a rest, first try to end resting (measured off)
    every_proposal: bool = False  # --explore: every proposal kind at every edge (proposals.py)
    p_inside: float = 0.5  # p1 of Sec. IV-B: sample inside the region
    p_edge: float = 0.375  # p2: sample on an edge; the rest on a vertex
    time_scale: float = 1.0  # knots of every leg x this: a slower motion (issue #17)
    # --- the quasi-static screen of a motion's knots before its contact call (issue #17) ---
    screen_knots: bool = True  # discard motions with a knot no forces can balance
    screen_retimes: int = 2  # slower retries (twice the knots each) of an inertial failure
    # --- contact optimisation ---
    slip_speed: float = 1e-3  # m/s below which a contact point counts as sticking
    facet_margin: float = 0.05  # fingers stay this fraction of a facet away from its ends
    finger_reach: float = 0.15  # metres beyond the object a free finger may wander
    weight_force: float = 1.0  # J: squared finger forces
    weight_acceleration: float = 1e-3  # J: squared finger accelerations
    weight_margin: float = 0.1  # J: friction-cone robustness margin beta (Fig. 6)
    torque_tolerance: float = 1e-6  # exact torque residual accepted, x m g radius
    coarse_segments: int = 1  # envelope pieces of the first (relaxed) solve
    # the exact torque w = s0 g of a finger still sticking where the window's boundary
    # left it (contact/model_envelope.py, add_exact_from_boundary); off only to measure it
    exact_boundary_torque: bool = True
    polish_rounds: int = 6  # linearised exact-torque LPs (trust radius halved) before giving up
    exact_polish: bool = True  # re-solve with contact points fixed so torques are exact
    finger_sweeps: bool = True  # keep idle fingers' straight moves out of a turning object
    sweep_rounds: int = 3  # re-solves of a contact call with more finger moves kept out
    # re-solves of a feasibility call with the envelope cut where its torques were not
    # exact and the polish found none (contact/optimise.py, _refined). Off: on the peg
    # they proved nearly every such window infeasible but solved no more seeds, at about
    # a third fewer calls per minute (docs/performance.md, "Inexact windows")
    envelope_refinements: int = 0
    grasp_candidates: int = 16  # constant grasps tried before a feasibility call's MILP
    grasp_min_steps: int = 10  # ... in calls of at least this many steps (short: MILP first)
    oa_iterations: int = 20  # outer-approximation rounds of the final (cost) solve
    # the final cost J over the whole plan, from the plan's contacts (issue #16), instead
    # of over the last window; and its outer-approximation masters for a proven bound
    # (each up to mip_node_limit nodes; none by default: slow, search/plan_cost.py)
    plan_cost: bool = True
    plan_cost_rounds: int = 0
    # a proven lower bound on the whole plan's J from blocks of this many steps, their
    # coupling dropped (0: none; off by default: 0.5-6 minutes a plan, contact/bound.py)
    plan_cost_bound_steps: int = 0
    qp_by_cutting_planes: bool = False  # fixed-schedule QPs as LPs on J's cuts (convex.py)
    incremental: bool = True  # solve only a window of recent steps plus the new motion
    window: int = 2  # steps of the accepted prefix left free in incremental mode
    wide_window: int = 8  # prefix steps freed on a retry when the narrow window fails
    successor_order: str = "value"  # "value" (Sec. IV-A.3) or "random" (an ablation)
    # rest steps before a motion on every other try, and before a failing later chunk on
    # the table (table_rests): the fingers regrasp while the object rests
    dwell_steps: int = 3
    chunk_steps: int = 6  # new steps per contact optimisation call in incremental mode
    # traversal: a later chunk of a motion whose narrow window fails is tried once more
    # after dwell_steps of rest, the table holding the object while the fingers move,
    # before the wide window (search/windows.py, _rest_before). On: the ten traversal
    # suite tasks 7 against 5 of 10, the traversal unpeg 10 of 10 either way (seeds 0-9,
    # 60 s, one batch; docs/performance.md, "Rests on the table")
    table_rests: bool = True
    # a motion whose later chunk fails: solved once more in one call (search/windows.py).
    # Off: it bought no paper task at 60 s and cost the corridor (its whole-motion calls
    # ran 4-18 s), docs/performance.md, "The whole motion in one call"
    whole_motion_retry: bool = False
    mip_node_limit: int = 500  # HiGHS branch-and-bound nodes per MILP solve (work, not s)

    def __post_init__(self) -> None:
        """Validate every field; raise ``OptionsError`` naming the first bad one."""
        lo, hi = self.slice_range
        _check(math.isfinite(lo) and math.isfinite(hi) and lo <= hi, "slice_range",
               "finite lo <= hi", self.slice_range)
        _check(self.slices == 1 or hi > lo, "slice_range", "a non-empty range", self.slice_range)
        for name, (low, high) in WHOLE_RANGES.items():
            _check_whole(getattr(self, name), name, low, high)
        for name in POSITIVE:
            _check_number(getattr(self, name), name, positive=True)
        for name in NON_NEGATIVE:
            _check_number(getattr(self, name), name, positive=False)
        for name in FLAGS:
            _check(isinstance(getattr(self, name), bool), name, "true or false",
                   getattr(self, name))
        _check(self.dt <= MAX_DT, "dt", f"at most {MAX_DT:g} s", self.dt)
        _check(isinstance(self.time_scale, int | float) and not isinstance(self.time_scale, bool)
               and 1.0 <= self.time_scale <= MAX_TIME_SCALE, "time_scale",
               f"a number from 1 to {MAX_TIME_SCALE:g}", self.time_scale)
        _check(self.time_limit <= MAX_TIME_LIMIT, "time_limit", f"at most {MAX_TIME_LIMIT:g} s",
               self.time_limit)
        # The standard (docs/design.md, "Contacts that touch"): no option can loosen it.
        _check(self.contact_tolerance <= MAX_CONTACT_DISTANCE, "contact_tolerance",
               f"at most {MAX_CONTACT_DISTANCE:g} m", self.contact_tolerance)
        _check(self.torque_tolerance <= MAX_TORQUE_RESIDUAL, "torque_tolerance",
               f"at most {MAX_TORQUE_RESIDUAL:g} (of m g R)", self.torque_tolerance)
        _check(self.contact_snap <= 0.05, "contact_snap", "at most 0.05 m", self.contact_snap)
        _check(self.facet_margin < 0.5, "facet_margin", "less than 0.5 (of a facet)",
               self.facet_margin)
        _check(isinstance(self.solver, str) and bool(self.solver), "solver", "a solver name",
               self.solver)
        _check(self.successor_order in ("value", "random"), "successor_order",
               "'value' or 'random'", self.successor_order)
        _check(self.envelope_encoding in ENVELOPE_ENCODINGS, "envelope_encoding",
               " or ".join(f"'{e}'" for e in ENVELOPE_ENCODINGS), self.envelope_encoding)
        _check(self.p_inside + self.p_edge <= 1, "p_inside/p_edge",
               "probabilities summing to at most 1", (self.p_inside, self.p_edge))

    def with_overrides(self, **changes: Any) -> PlannerOptions:
        """Return a copy with the given fields replaced (``None`` values are ignored)."""
        known = {f.name for f in fields(self)}
        unknown = set(changes) - known
        if unknown:
            raise OptionsError(f"unknown planner options: {sorted(unknown)}")
        return replace(self, **{k: v for k, v in changes.items() if v is not None})

    def explored(self) -> PlannerOptions:
        """``--explore``: twice the motions per edge (at most MAX_SAMPLES) and no edge given
        up (``edge_rejections`` 0), and every proposal kind at every edge (supported pivots
        after the straight line and the pivot; proposals.py)."""
        return replace(self, max_samples=min(2 * self.max_samples, MAX_SAMPLES),
                       edge_rejections=0, every_proposal=True)

    def slice_angles(self) -> tuple[float, ...]:
        """The regular orientation slices (radians), both ends of the range included."""
        lo, hi = self.slice_range
        if self.slices == 1:
            return (lo,)
        step = (hi - lo) / (self.slices - 1)
        return tuple(lo + k * step for k in range(self.slices))


def _check_whole(value: object, name: str, lo: int, hi: int) -> None:
    ok = isinstance(value, int) and not isinstance(value, bool) and lo <= value <= hi
    _check(ok, name, f"a whole number from {lo} to {hi}", value)


def _check_number(value: object, name: str, positive: bool) -> None:
    ok = isinstance(value, int | float) and not isinstance(value, bool) \
        and math.isfinite(value) and (value > 0 if positive else value >= 0)
    _check(ok, name, "a positive number" if positive else "a number, 0 or more", value)


def _check(ok: bool, name: str, expected: str, got: object) -> None:
    if not ok:
        raise OptionsError(f"planner.{name}: expected {expected} (got {got!r})")
