"""The lines ``vimiqp plan`` prints after planning (vimiqp.cli.plan.summary)."""

from __future__ import annotations

from pathlib import Path

from tests.scenes import square_scenario
from vimiqp.cli.plan import summary
from vimiqp.planfile import PlanStats
from vimiqp.search.trajectory import plan_from_trajectory


def test_a_plan_without_steps_says_that_verify_checked_only_its_file() -> None:
    """A timeout's plan file passes ``verify`` (it is well formed), but there was no motion
    to check: the line must not read as if physics had been verified."""
    timeout = plan_from_trajectory(square_scenario(), None, "timeout", "time limit of 3 s",
                                   PlanStats(planning_time_s=3.0), ())
    lines = summary(timeout, Path("out/square/plan.json"), verified=True).splitlines()
    verify = next(line for line in lines if line.strip().startswith("verify:"))
    assert verify.strip() == "verify: pass (the plan has no steps: only its file was checked)"
    assert lines[0].startswith(f"{timeout.scenario}: ") and "3.00 s" in lines[0]
