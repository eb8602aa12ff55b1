"""Plan files (`vimiqp.plan/1`, see docs/plan-format.md): dataclasses, JSON, atomic writes.

``model`` holds the plan's dataclasses, ``stats`` the typed ``stats`` object, ``io`` the
JSON writer and the checking reader. Everything is SI and in the world frame; angles in
radians.
"""

from vimiqp.planfile.io import plan_from_dict, plan_to_dict, read_plan, write_plan
from vimiqp.planfile.model import (
    FORMAT,
    STATUSES,
    ContactForce,
    FingerState,
    Plan,
    PlanObject,
    Status,
    Step,
    Vec,
)
from vimiqp.planfile.stats import (
    CheckStats,
    FinalCto,
    PlanStats,
    RoadmapStats,
    ScreenStats,
    SearchStats,
    SimulationStats,
    VerificationStats,
    stats_from_dict,
    stats_to_dict,
)

__all__ = [
    "FORMAT", "STATUSES", "CheckStats", "ContactForce", "FinalCto", "FingerState", "Plan",
    "PlanObject", "PlanStats", "RoadmapStats", "ScreenStats", "SearchStats", "SimulationStats",
    "Status",
    "Step", "Vec",
    "VerificationStats", "plan_from_dict", "plan_to_dict", "read_plan", "stats_from_dict",
    "stats_to_dict", "write_plan",
]
