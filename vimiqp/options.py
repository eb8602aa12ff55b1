"""Planner options: one frozen, validated object.

The keys of a scenario's ``planner:`` block map onto the first fields; the
others are tuning knobs with defaults chosen by measurement (docs/design.md).
Angles here are radians; lengths metres; times seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Any


@dataclass(frozen=True)
class PlannerOptions:
    """Every option of the planner, validated on construction."""

    # --- the scenario file's planner block (vimiqp.scenario/1) ---
    slices: int = 7
    slice_range: tuple[float, float] = (-math.pi / 2, math.pi / 2)
    dt: float = 0.1
    max_samples: int = 20
    mccormick_segments: int = 12
    seed: int = 0
    time_limit: float = 120.0
    # --- solver ---
    solver: str = "highs"
    mip_gap: float = 1e-3  # relative gap of the final (cost) contact optimisation
    # --- geometry tolerances (metres) ---
    touch_tolerance: float = 1e-6  # a pose touching the environment is in C-free
    contact_tolerance: float = 2e-3  # object/environment distance that counts as contact
    finger_radius: float = 2e-3  # fingers keep this clearance from walls
    # --- motion level ---
    max_step_translation: float = 0.1  # metres the object may move in one step
    max_step_rotation: float = math.radians(20.0)  # radians it may turn in one step
    pivot_samples: bool = True  # also try turning about a touching corner (tries 2-3)
    every_proposal: bool = False  # --explore: every proposal kind at every edge (proposals.py)
    p_inside: float = 0.5  # p1 of Sec. IV-B: sample inside the region
    p_edge: float = 0.375  # p2: sample on an edge; the rest on a vertex
    # --- contact optimisation ---
    slip_speed: float = 1e-3  # m/s below which a contact point counts as sticking
    facet_margin: float = 0.05  # fingers stay this fraction of a facet away from its ends
    finger_reach: float = 0.15  # metres beyond the object a free finger may wander
    weight_force: float = 1.0  # J: squared finger forces
    weight_acceleration: float = 1e-3  # J: squared finger accelerations
    weight_margin: float = 0.1  # J: friction-cone robustness margin beta (Fig. 6)
    torque_tolerance: float = 0.04  # unpolished envelope torque error kept, x m g radius
    coarse_segments: int = 1  # envelope pieces of the first (relaxed) solve
    polish_rounds: int = 6  # linearised exact-torque LPs (trust radius halved) before giving up
    exact_polish: bool = True  # re-solve with contact points fixed so torques are exact
    grasp_candidates: int = 16  # constant grasps tried before a feasibility call's MILP
    grasp_min_steps: int = 10  # ... in calls of at least this many steps (short: MILP first)
    oa_iterations: int = 20  # outer-approximation rounds of the final (cost) solve
    incremental: bool = True  # solve only a window of recent steps plus the new motion
    window: int = 2  # steps of the accepted prefix left free in incremental mode
    wide_window: int = 8  # prefix steps freed on a retry when the narrow window fails
    successor_order: str = "value"  # "value" (Sec. IV-A.3) or "random" (an ablation)
    dwell_steps: int = 3  # rest steps before a motion on every other try (regrasping)
    chunk_steps: int = 6  # new steps per contact optimisation call in incremental mode
    mip_node_limit: int = 500  # HiGHS branch-and-bound nodes per MILP solve (work, not s)

    def __post_init__(self) -> None:
        _check(self.slices >= 1, "slices", "at least 1", self.slices)
        lo, hi = self.slice_range
        _check(lo <= hi, "slice_range", "lo <= hi", self.slice_range)
        _check(self.slices == 1 or hi > lo, "slice_range", "a non-empty range", self.slice_range)
        for name in ("dt", "time_limit", "mip_gap", "max_step_translation", "max_step_rotation",
                     "contact_tolerance", "slip_speed"):
            value = getattr(self, name)
            _check(math.isfinite(value) and value > 0, name, "a positive number", value)
        _check(self.max_samples >= 1, "max_samples", "at least 1", self.max_samples)
        _check(self.mccormick_segments >= 1, "mccormick_segments", "at least 1",
               self.mccormick_segments)
        _check(self.window >= 0, "window", "0 or more", self.window)
        _check(self.mip_node_limit >= 1, "mip_node_limit", "at least 1", self.mip_node_limit)
        _check(self.grasp_candidates >= 0, "grasp_candidates", "0 or more",
               self.grasp_candidates)
        _check(self.grasp_min_steps >= 1, "grasp_min_steps", "at least 1", self.grasp_min_steps)
        _check(self.successor_order in ("value", "random"), "successor_order",
               "'value' or 'random'", self.successor_order)
        _check(0 <= self.p_inside and 0 <= self.p_edge and self.p_inside + self.p_edge <= 1,
               "p_inside/p_edge", "probabilities summing to at most 1",
               (self.p_inside, self.p_edge))

    def with_overrides(self, **changes: Any) -> PlannerOptions:
        """Return a copy with the given fields replaced (``None`` values are ignored)."""
        known = {f.name for f in fields(self)}
        unknown = set(changes) - known
        if unknown:
            raise ValueError(f"unknown planner options: {sorted(unknown)}")
        return replace(self, **{k: v for k, v in changes.items() if v is not None})

    def explored(self) -> PlannerOptions:
        """``--explore``: twice the motions per edge, and every proposal kind at every edge
        (supported pivots after the straight line and the pivot; proposals.py)."""
        return replace(self, max_samples=2 * self.max_samples, every_proposal=True)

    def slice_angles(self) -> tuple[float, ...]:
        """The regular orientation slices (radians), both ends of the range included."""
        lo, hi = self.slice_range
        if self.slices == 1:
            return (lo,)
        step = (hi - lo) / (self.slices - 1)
        return tuple(lo + k * step for k in range(self.slices))


def _check(ok: bool, name: str, expected: str, got: object) -> None:
    if not ok:
        raise ValueError(f"planner.{name}: expected {expected} (got {got!r})")
