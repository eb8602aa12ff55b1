"""Simulation options: one frozen, validated object (``SimulationOptions``).

Units: seconds, metres, newtons, kilograms, degrees only where a name says ``_deg``.
The defaults were chosen by measurement on the hand-checked plans and the six paper
plans (docs/simulation.md, "Options"); every field is checked on construction and a bad
value raises ``OptionsError`` naming it (``simulation.NAME: expected ... (got ...)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import Any

from vimiqp.errors import OptionsError

__all__ = ["DEFAULT_MAX_FORCE", "SimulationOptions"]

DEFAULT_MAX_FORCE = 10.0  # N: a finger's force limit when neither plan nor scenario gives one
MAX_STEPS = 20_000_000  # simulator steps in one run: far beyond any plan, bounds the run time

POSITIVE = ("timestep", "solref_timeconst", "solref_dampratio", "kp", "kd", "finger_radius",
            "finger_mass", "position_tolerance", "angle_tolerance_deg", "track_threshold",
            "drop_distance", "impratio", "thickness", "finger_friction_scale")


@dataclass(frozen=True)
class SimulationOptions:
    """Every option of ``vimiqp simulate``, validated on construction.

    - ``timestep`` (s): MuJoCo's integration step; the plan's ``dt`` must be a whole
      multiple of it within 1e-9 s relative (it is for the defaults and every plan dt
      that is a multiple of 1 ms).
    - ``solref_timeconst`` (s), ``solref_dampratio``: MuJoCo's contact ``solref``, the
      time constant and damping ratio of the soft contact's spring-damper. MuJoCo needs
      the time constant at least twice the timestep (it clamps it otherwise).
    - ``solimp``: MuJoCo's contact impedance (dmin, dmax, width m, midpoint, power); the
      closer dmin and dmax are to 1, the harder the contact.
    - ``impratio``: friction-to-normal impedance ratio (elliptic cones); above 1 it makes
      sticking friction stiffer, so a held object creeps less.
    - ``kp`` (N/m), ``kd`` (N s/m): each finger's position gains about its planned path;
      the planned contact force is added as feed-forward.
    - ``finger_radius`` (m), ``finger_mass`` (kg): the finger spheres (gravity
      compensated).
    - ``position_tolerance`` (m), ``angle_tolerance_deg`` (degrees): the final pose error
      that passes.
    - ``track_threshold`` (m): the tracking error whose first crossing is reported.
    - ``drop_distance`` (m): the centre of mass this far below its planned height
      (sagittal plane) counts as dropped.
    - ``thickness`` (m): the object's extrusion out of the plane; the world's is wider.
    - ``finger_friction_scale``: multiplies the plan's finger friction coefficient (1: the
      plan's own). For what-if studies of friction margin: fingers always stick
      (plan-format rule 3), so more friction only adds margin; the environment and the
      table are left alone, since their sliding contacts would drag harder.
    """

    timestep: float = 5e-4
    solref_timeconst: float = 0.02
    solref_dampratio: float = 1.0
    solimp: tuple[float, float, float, float, float] = (0.99, 0.99, 1e-3, 0.5, 2.0)
    impratio: float = 10.0
    kp: float = 300.0
    kd: float = 10.0
    finger_radius: float = 2e-3
    finger_mass: float = 0.05
    position_tolerance: float = 0.01
    angle_tolerance_deg: float = 3.0
    track_threshold: float = 0.01
    drop_distance: float = 0.02
    thickness: float = 0.1
    finger_friction_scale: float = 1.0

    def __post_init__(self) -> None:
        """Check every field; raise ``OptionsError`` naming the first bad one."""
        for name in POSITIVE:
            value = getattr(self, name)
            ok = isinstance(value, int | float) and not isinstance(value, bool) \
                and math.isfinite(value) and value > 0
            _check(ok, name, "a positive number", value)
        _check(self.timestep <= 0.01, "timestep", "at most 0.01 s", self.timestep)
        _check(self.solref_timeconst >= 2 * self.timestep, "solref_timeconst",
               "at least twice the timestep (MuJoCo clamps it otherwise)",
               self.solref_timeconst)
        _check(self.impratio >= 1, "impratio", "at least 1", self.impratio)
        imp = self.solimp
        ok = isinstance(imp, tuple) and len(imp) == 5 and all(
            isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
            for v in imp)
        _check(ok, "solimp", "five finite numbers (dmin, dmax, width, midpoint, power)", imp)
        dmin, dmax, width, mid, power = imp
        _check(0 < dmin < 1 and 0 < dmax < 1, "solimp", "dmin and dmax in (0, 1)", imp)
        _check(width > 0 and 0 < mid < 1 and power >= 1, "solimp",
               "width > 0, midpoint in (0, 1), power >= 1", imp)

    def with_overrides(self, **changes: Any) -> SimulationOptions:
        """A copy with the given fields replaced (``None`` values are ignored)."""
        known = {f.name for f in fields(self)}
        unknown = sorted(set(changes) - known)
        if unknown:
            raise OptionsError(f"unknown simulation options: {unknown}")
        return replace(self, **{k: v for k, v in changes.items() if v is not None})

    @property
    def angle_tolerance(self) -> float:
        """``angle_tolerance_deg`` in radians."""
        return math.radians(self.angle_tolerance_deg)


def _check(ok: bool, name: str, expected: str, got: object) -> None:
    if not ok:
        raise OptionsError(f"simulation.{name}: expected {expected} (got {got!r})")
