"""What a simulation measured, as frozen records, and their JSON (``simulation.json``).

Everything is in the plan's frame and units: metres, newtons, seconds; poses
(x, y, theta) with theta in radians; angle *errors* in degrees (their names say
``_deg``). Forces are forces *on the object*, each the mean over the interval that
ends at its knot (the interval over which the plan's forces of that knot act).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from vimiqp.planfile import SimulationStats
from vimiqp.simulate.options import SimulationOptions

__all__ = ["FORMAT", "FingerRecord", "KnotRecord", "Simulation"]

FORMAT = "vimiqp.simulation/1"
Vec = tuple[float, float]
Pose = tuple[float, float, float]


@dataclass(frozen=True)
class FingerRecord:
    """One finger at one knot: planned and simulated force on the object (N), planned
    point and simulated sphere centre (m), planned contact, the share of the interval's
    simulator steps in which the sphere touched the object, and the share in which its
    commanded force was cut to the force limit."""

    planned_force: Vec
    simulated_force: Vec
    planned_position: Vec
    simulated_position: Vec
    planned_contact: bool
    touching: float
    saturated: float


@dataclass(frozen=True)
class KnotRecord:
    """The object at one knot: planned and simulated pose, the error of the centre of
    mass (m), of the angle (degrees) and the tracking error (m: the largest distance of
    an object vertex from its planned place); the fingers; the sum of the environment's
    forces and of the table's friction (N), planned and simulated (mean over the
    interval), and the most simultaneous environment contacts MuJoCo had."""

    step: int
    t: float
    planned_pose: Pose
    simulated_pose: Pose
    position_error: float
    angle_error_deg: float
    tracking_error: float
    fingers: tuple[FingerRecord, ...]
    planned_environment: Vec
    simulated_environment: Vec
    environment_contacts: int
    planned_ground: Vec
    simulated_ground: Vec


@dataclass(frozen=True)
class Simulation:
    """A plan executed open-loop in MuJoCo. ``passed``: the object ends within the
    tolerances of ``options`` (and the simulation did not diverge). Final errors are at
    the last knot; ``first_divergence_step`` is the first knot whose tracking error
    exceeds ``options.track_threshold`` (None: never); ``dropped``/``left_world``/
    ``diverged`` carry the first knot where they happened (None: never). ``wall_time_s``
    is measured (model build and run), ``plan_duration_s`` the plan's own span."""

    scenario: str
    plane: str
    passed: bool
    final_position_error: float
    final_angle_error_deg: float
    worst_tracking_error: float
    worst_tracking_step: int
    first_divergence_step: int | None
    dropped_step: int | None
    left_world_step: int | None
    diverged_step: int | None
    max_force: float
    max_force_source: str
    plan_duration_s: float
    wall_time_s: float
    simulator_steps: int
    options: SimulationOptions
    knots: tuple[KnotRecord, ...]
    diagnosis: str = ""

    @property
    def dropped(self) -> bool:
        return self.dropped_step is not None

    @property
    def left_world(self) -> bool:
        return self.left_world_step is not None

    def stats(self) -> SimulationStats:
        """The record ``stats.simulation`` of the plan file keeps."""
        return SimulationStats(
            passed=self.passed, final_position_error_m=_finite(self.final_position_error),
            final_angle_error_deg=_finite(self.final_angle_error_deg),
            worst_tracking_error_m=_finite(self.worst_tracking_error),
            worst_tracking_step=self.worst_tracking_step,
            first_divergence_step=self.first_divergence_step, dropped_step=self.dropped_step,
            left_world_step=self.left_world_step, wall_time_s=self.wall_time_s,
            diagnosis=self.diagnosis)

    def summary(self) -> dict[str, Any]:
        """The figures ``stats.simulation`` and the batch summary keep (no per-knot data)."""
        return {
            "passed": self.passed,
            "final_position_error_m": _finite(self.final_position_error),
            "final_angle_error_deg": _finite(self.final_angle_error_deg),
            "worst_tracking_error_m": _finite(self.worst_tracking_error),
            "worst_tracking_step": self.worst_tracking_step,
            "first_divergence_step": self.first_divergence_step,
            "dropped": self.dropped, "dropped_step": self.dropped_step,
            "left_world": self.left_world, "left_world_step": self.left_world_step,
            "diverged_step": self.diverged_step,
            "max_force_n": self.max_force, "max_force_source": self.max_force_source,
            "plan_duration_s": self.plan_duration_s, "wall_time_s": self.wall_time_s,
            "simulator_steps": self.simulator_steps,
            "diagnosis": self.diagnosis,
        }

    def as_dict(self) -> dict[str, Any]:
        """The JSON of ``simulation.json``: format, scenario, summary, options, knots."""
        return {"format": FORMAT, "scenario": self.scenario, "plane": self.plane,
                **self.summary(),
                "position_tolerance_m": self.options.position_tolerance,
                "angle_tolerance_deg": self.options.angle_tolerance_deg,
                "options": _options_dict(self.options),
                "knots": [_knot_dict(k) for k in self.knots]}


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _options_dict(options: SimulationOptions) -> dict[str, Any]:
    d = dataclasses.asdict(options)
    d["solimp"] = list(options.solimp)
    return d


def _knot_dict(k: KnotRecord) -> dict[str, Any]:
    return {
        "step": k.step, "t": k.t, "planned_pose": list(k.planned_pose),
        "simulated_pose": list(k.simulated_pose), "position_error_m": k.position_error,
        "angle_error_deg": k.angle_error_deg, "tracking_error_m": k.tracking_error,
        "fingers": [{"planned_force": list(f.planned_force),
                     "simulated_force": list(f.simulated_force),
                     "planned_position": list(f.planned_position),
                     "simulated_position": list(f.simulated_position),
                     "planned_contact": f.planned_contact, "touching": f.touching,
                     "saturated": f.saturated} for f in k.fingers],
        "environment": {"planned": list(k.planned_environment),
                        "simulated": list(k.simulated_environment),
                        "contacts": k.environment_contacts},
        "ground": {"planned": list(k.planned_ground), "simulated": list(k.simulated_ground)},
    }
