"""Cheap, sound proofs that no plan exists, run before the search (issue #20).

A plan starts at rest at the start pose (plan-format rule 5: the object is at rest before
step 0) and the task ends with the object resting at the goal pose. If the holding LP of
``vimiqp.contact.holding`` is infeasible at either pose, no finger forces within their
bounds, with the environment contacts there, can hold the object still: the plan's status
is ``infeasible``. The LP is a relaxation of the true holding problem, so a pose it
rejects is truly impossible; a pose it accepts proves nothing.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

from vimiqp.contact.holding import Holding, holding_at_rest, reaching_fingers, weight
from vimiqp.options import PlannerOptions
from vimiqp.scenario import Pose, Scenario

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Disproof:
    """Why no plan exists: the pose that cannot be held (``which`` is start or goal)."""

    which: str
    pose: Pose
    message: str


def disprove(scenario: Scenario, options: PlannerOptions,
             time_limit: float = 10.0) -> Disproof | None:
    """The first of the start and goal poses that cannot be held at rest, or None when
    neither is proven impossible (which proves nothing about the plan)."""
    for which, pose in (("start", scenario.start), ("goal", scenario.goal)):
        if not reaching_fingers(scenario, pose.as_tuple()):
            return Disproof(which, pose, f"fingers.workspace: no finger can reach the object "
                            f"at the {which} pose{_robot(scenario)}")
        held = holding_at_rest(scenario, pose.as_tuple(), options, time_limit)
        log.debug("holding LP at the %s pose: %s", which, held.status)
        if not held.held:
            return Disproof(which, pose, _message(scenario, which, pose, held, options,
                                                  time_limit))
    return None


def _robot(scenario: Scenario) -> str:
    robot = scenario.fingers.limits.robot
    return f" (robot {robot})" if robot else ""


def _message(scenario: Scenario, which: str, pose: Pose, held: Holding,
             options: PlannerOptions, time_limit: float) -> str:
    """Names the pose and the reason (units: m, degrees, N); the workspace limit when the
    pose could be held without it."""
    f = scenario.fingers
    where = f"{which} pose {pose.text()} cannot be held at rest"
    if f.limits.workspaces is not None and holding_at_rest(
            scenario, pose.as_tuple(), options, time_limit, with_workspaces=False).held:
        reach = reaching_fingers(scenario, pose.as_tuple())
        return (f"fingers.workspace: the {where} by the fingers that reach it there "
                f"({', '.join(str(c) for c in reach)}{_robot(scenario)}); "
                f"{f.count} fingers without workspace limits could hold it")
    fingers = (f"{f.count} fingers of at most {f.max_force:g} N "
               f"(friction {scenario.friction.finger:g})")
    if held.contacts == 0 and f.count * f.max_force < weight(scenario):
        return (f"{where}: it touches nothing, and {fingers} give at most "
                f"{f.count * f.max_force:g} N < its weight {weight(scenario):.4g} N")
    return (f"{where}: no forces of {fingers} and of its {held.contacts} environment "
            f"contacts (friction {scenario.friction.environment:g}) balance its weight "
            f"{weight(scenario):.4g} N and their torques (holding LP infeasible)")

