"""The verifier's result types and every threshold it applies, each a named constant.

A check reports the worst figure found over the whole plan, its threshold and where it
occurs. Rule numbers are those of docs/plan-format.md (0: the plan copies its scenario).
Units are SI: lengths in m, angles in rad, forces in N, speeds in m/s; balances are
fractions of m 9.81 (force) and m 9.81 R (torque).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

# --- thresholds ---------------------------------------------------------------------------
ENDPOINT_TOL = 1e-6  # rule 1: first/last pose vs start/goal, position (m) and angle (rad)
PENETRATION_TOL = 1e-3  # rule 2: depth of the object outside the free space (m)
SWEEP_STEP = 2e-3  # rules 2, 3: no point moves more than this between two sweep samples (m)
# Rules 2, 3: a pair of steps needing more sub-steps fails (20 m of travel; a planned step
# moves a few cm); so does a plan needing more in all (the check stays well under a minute).
MAX_SWEEP_SUBSTEPS = 10_000
MAX_SWEEP_CHECKS = 200_000
FINGER_FACET_TOL = 1e-4  # rule 3: distance of a contact finger from its facet segment (m)
CONE_TOL = 1e-4  # rules 3, 4: tangential force beyond mu * normal, or pulling force (N)
IDLE_FORCE_TOL = 1e-6  # rule 3: force of a finger with facet null (N)
FINGER_CLEARANCE_TOL = 1e-4  # rule 3: a finger inside the object or outside the free space (m)
# Rule 3: a finger pushing on a facet is on its outer side. The point this far from the
# finger along minus the facet's inward normal must be in the free space (within
# FINGER_CLEARANCE_TOL): a finger squeezed between a facet and a wall flush with it is not.
# 1 mm is half the planner's default finger radius, which keeps fingers 2 mm from walls.
FINGER_PROBE = 1e-3
STICKING_TOL = 1e-4  # rule 3: body-frame drift of a finger kept on one facet, per step (m)
# Rule 3: an idle finger's straight move between two steps is checked at s = k/N,
# k = 1..N-1, N at least this (more when a point moves more than SWEEP_STEP between samples).
FINGER_SWEEP_POINTS = 16
ENV_CONTACT_TOL = 1e-4  # rule 4: environment force point to the object's outline and the world (m)
NORMAL_LENGTH_TOL = 1e-6  # rule 4: | |normal| - 1 |
NORMAL_PROBE = 1e-3  # rule 4: probe distance to tell which way a normal points (m)
# Rule 4: angle (rad) between an environment normal and the normals the geometry allows
# at its point (an edge's normal, a facet's inward normal, or the cone between them).
NORMAL_ANGLE_TOL = 5e-3
GROUND_POINT_TOL = 1e-4  # rule 4: ground force point outside the object (m)
GROUND_SUM_RTOL = 1e-6  # rule 4: relative slack on sum |f| <= mu_ground m g
# Rule 4: while every vertex and every ground-force point slides, sum |f| = mu_ground m g
# within this fraction.
GROUND_SLIDING_RTOL = 0.01
MOVING_SPEED = 1e-3  # rule 4: a body point faster than this (m/s) is sliding
# Rule 4: angle between a sliding point's ground force and minus its velocity. The paper
# (Sec. V-B) sets that force to -mu v/|v| exactly for the known motion, so only rounding
# separates the two; 1e-3 rad (0.06 degrees) leaves room for that and nothing else.
GROUND_ANGLE_TOL = 1e-3
# Rule 4: at a sliding environment contact, |f_t + sign(slip) mu f_n| (N): the friction
# opposes the slip and lies on the cone's edge. The same absolute slack as the cone check.
DISSIPATION_TOL = CONE_TOL
FORCE_ZERO = 1e-9  # N: a ground force smaller than this has no direction to check
# Rule 5: the balances the project promises, 1e-6 of m g R (docs/design.md, "Normalisation"):
# the force residual times R within 1e-6 m g R is the force within 1e-6 of m g. The planner
# keeps every window within it (torque_tolerance, capped at 1e-6; search/exactness.py).
FORCE_BALANCE_TOL = 1e-6  # rule 5: |m a - sum f - m g| / (m 9.81)
TORQUE_BALANCE_TOL = 1e-6  # rule 5: |I alpha - sum r x f| / (m 9.81 R)
GRAVITY_TOL = 1e-6  # rule 5: plan gravity vs the plane's (m/s^2)
SCENARIO_TOL = 1e-9  # rule 0: plan copy of the scenario (m, rad, kg, m/s)
MASS_PROPERTY_TOL = 1e-6  # rule 0: com (m) and relative inertia vs a uniform polygon
# Rule 6, the finger limits. The planner encodes the speed and separation discs by polygons
# inside the allowed sets (vimiqp.finger_limits), so its plans meet the exact norms checked
# here; the tolerances leave room for the solver's feasibility tolerance and rounding only.
WORKSPACE_TOL = 1e-6  # rule 6: a finger, or its straight move, outside its workspace (m)
SPEED_TOL = 1e-6  # rule 6: travel per step beyond max_speed * dt (m)
SEPARATION_TOL = 1e-6  # rule 6: two fingers' distance outside [min, max] (m)
ORDER_TOL = 1e-6  # rule 6: axis . (p_c - p_{c+1}) beyond the slack (m)
AXIS_LENGTH_TOL = 1e-6  # rule 6: | |order axis| - 1 |

Found = Iterable[tuple[float, str]]  # (figure, where) pairs of one check


@dataclass(frozen=True)
class Check:
    """One verified property: the worst value found over the plan and where it occurs."""

    name: str
    rule: int  # plan-format rule 1..6 (0: matches the scenario)
    value: float  # worst figure found, SI units (see the thresholds above)
    threshold: float
    passed: bool
    where: str  # e.g. "step 7, finger 1"

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready; infinite values (nothing sensible to measure) become null."""
        value = self.value if math.isfinite(self.value) else None
        return {"name": self.name, "rule": self.rule, "value": value,
                "threshold": self.threshold, "passed": self.passed, "where": self.where}


@dataclass(frozen=True)
class Verification:
    """All checks of one plan; ``passed`` iff every check passed."""

    checks: tuple[Check, ...]
    passed: bool

    @property
    def failures(self) -> tuple[Check, ...]:
        """The checks that failed, in order."""
        return tuple(c for c in self.checks if not c.passed)

    def failed_rules(self) -> str:
        """E.g. ``rule 3 (finger cone at step 3, finger 0); rule 5 (force balance at step 2)``."""
        return "; ".join(f"rule {c.rule} ({c.name} at {c.where})" for c in self.failures)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready, for a plan's ``stats.verification``."""
        return {"passed": self.passed, "checks": [c.as_dict() for c in self.checks]}


def worst(name: str, rule: int, threshold: float, found: Found) -> Check:
    """The check named ``name``: the largest figure found (0 when nothing was checked). A
    figure that is not a number (a degenerate facet, say) counts as infinite: it fails."""
    figures = ((math.inf if math.isnan(v) else v, w) for v, w in found)
    value, where = max(figures, key=lambda item: item[0], default=(0.0, "nothing to check"))
    return Check(name, rule, float(value), threshold, bool(value <= threshold), where)
