"""CI regression over the shipped scenarios: each keeps the outcome stored in baseline.json.

Every scenario is planned once per session (two worker processes, no pictures), with the
time limit its baseline entry records. Against the baseline: the status is the same (an
unsolved search may end in timeout or exhausted, whichever the machine's speed gives); a
`solved` plan passes the independent verifier (with its scenario), takes exactly the
baseline's steps and contact calls, and its final objective agrees to 1e-6 (the
tolerances stated in baseline.json): decisions depend only on the scenario, the options
and the seed, never on the machine's speed. Wall-clock
time is never checked. After a deliberate change, ``make regression-update`` rewrites the
baseline and the diff shows what changed.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from vimiqp.planfile import read_plan
from vimiqp.runs.batch import BatchRow
from vimiqp.scenario.reader import load_scenario
from vimiqp.verify import verify_plan

from .update_baseline import BASELINE, FORMAT, environment, run, scenario_files

pytestmark = pytest.mark.slow


def _baseline() -> dict[str, Any]:
    data = json.loads(BASELINE.read_text(encoding="utf-8"))
    assert data["format"] == FORMAT
    return data


@pytest.fixture(scope="module")
def outcomes(tmp_path_factory: pytest.TempPathFactory) -> dict[str, BatchRow]:
    """Plan every scenario once: file stem -> summary row."""
    entries = _baseline()["scenarios"]
    files = [f for f in scenario_files() if f.stem in entries]
    limits = {f.stem: float(entries[f.stem]["time_limit_s"]) for f in files}
    rows = run(files, limits, tmp_path_factory.mktemp("regression"))
    return {f.stem: r for f, r in zip(files, rows, strict=True)}


def test_every_scenario_has_a_baseline() -> None:
    """A new scenario file must come with its baseline entry (make regression-update)."""
    assert sorted(f.stem for f in scenario_files()) == sorted(_baseline()["scenarios"])


def test_environment_matches_the_baseline() -> None:
    """Plans are compared only with the versions they were made with: run ``make install``
    (constraints.txt) to get them, or ``make upgrade`` to move the pins and the baseline."""
    recorded = _baseline()["environment"]
    found = environment()
    assert {k: found.get(k) for k in recorded} == recorded


def _within(found: float, expected: float, tol: dict[str, float]) -> bool:
    return abs(found - expected) <= max(tol["rel"] * abs(expected), tol["abs"])


# Which of the search's give-up outcomes a run ends in depends on how far it gets before
# its time limit, i.e. on the machine's speed; a plan, once found, does not.
GIVE_UP = {"timeout", "exhausted"}


@pytest.mark.parametrize("stem", sorted(_baseline()["scenarios"]))
def test_status_matches_baseline(outcomes: dict[str, BatchRow], stem: str) -> None:
    """Solved and no_path stay exactly so; an unsolved search may end either way, or be
    solved (an improvement: then it must verify, and the baseline should be updated)."""
    expected = _baseline()["scenarios"][stem]["status"]
    row = outcomes[stem]
    if expected in GIVE_UP:
        assert row.status in GIVE_UP | {"solved"}, f"{stem}: {row.status}: {row.message}"
        if row.status == "solved" and row.plan is not None:
            assert verify_plan(read_plan(row.plan), load_scenario(Path(row.file))).passed
        return
    assert row.status == expected, f"{stem}: {row.status}: {row.message}"


@pytest.mark.parametrize("stem", sorted(stem for stem, e in _baseline()["scenarios"].items()
                                        if e["status"] == "solved"))
def test_solved_plan_is_verified_and_equals_baseline(outcomes: dict[str, BatchRow],
                                                       stem: str) -> None:
    """Reached the goal, passes every physics rule, and took exactly the steps and
    contact solves, at the same final cost, as the baseline."""
    base = _baseline()
    expected, tol = base["scenarios"][stem], base["tolerances"]
    row = outcomes[stem]
    assert row.status == "solved", f"{stem}: {row.status}: {row.message}"
    assert row.plan is not None
    plan = read_plan(row.plan)
    scenario = load_scenario(Path(row.file))
    assert plan.steps[-1].pose == pytest.approx(scenario.goal.as_tuple(), abs=1e-6)
    verification = verify_plan(plan, scenario)
    assert verification.passed, [c.as_dict() for c in verification.failures]
    assert _within(row.steps, expected["steps"], tol["steps"]), (row.steps, expected["steps"])
    assert _within(row.cto_calls, expected["cto_calls"], tol["cto_calls"]), \
        (row.cto_calls, expected["cto_calls"])
    if expected["objective"] is not None:
        assert row.objective is not None
        assert _within(row.objective, expected["objective"], tol["objective"]), \
            (row.objective, expected["objective"])
