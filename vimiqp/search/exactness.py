"""The standard any contacts the plan keeps must meet: exact torques (docs/design.md,
"Contacts that touch"), for a window of the search and for the whole plan's cost alike."""

from __future__ import annotations

from vimiqp.constants import GRAVITY
from vimiqp.contact import CtoResult
from vimiqp.options import PlannerOptions
from vimiqp.scenario import Scenario


def torque_scale(scenario: Scenario) -> float:
    """m g R (N m), R the largest com-to-vertex distance: the torques' unit."""
    shape = scenario.object
    return shape.mass * GRAVITY * shape.radius


def exact_enough(scenario: Scenario, options: PlannerOptions, result: CtoResult) -> bool:
    """Whether a contact call's exact torque residual is at most ``torque_tolerance``
    (1e-6) of m g R and its force residual at most as much of m g: the standard that
    ``vimiqp verify`` checks (rule 5), polished or not (an envelope solution can happen to
    be exact; one that is not is rejected, never kept approximately). The force balance
    is linear in the model, so only the solver's feasibility tolerance (1e-7 N) separates
    it from exact; the check keeps a light object (1 g: m g = 0.0098 N) to the standard
    too."""
    torque = result.torque_residual if result.torque_residual is not None else float("inf")
    force = result.force_residual if result.force_residual is not None else float("inf")
    weight = scenario.object.mass * GRAVITY
    return torque <= options.torque_tolerance * torque_scale(scenario) \
        and force <= options.torque_tolerance * weight
