"""``vimiqp bench --suite generated``: the table by class from the runs' records, and the
command's defaults (60 s and seed 0 for the suite; bench without --suite unchanged)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

from tests.paths import SCENARIOS
from vimiqp.cli.main import cli
from vimiqp.runs.bench import RunRecord
from vimiqp.runs.generated import (
    SuiteResult,
    SuiteSettings,
    class_of,
    suite_markdown,
    summarise_class,
)

GENERATED = SCENARIOS / "generated"


def _record(name: str, status: str, time_s: float, calls: int, verified: bool = True,
            message: str = "") -> RunRecord:
    return RunRecord(scenario=name, variant="generated", seed=0, status=status,
                     verified=verified, planning_time_s=time_s, cto_calls=calls,
                     message=message)


RECORDS = [_record("lift-step-00-l", "solved", 10.0, 4),
           _record("lift-step-01-t", "solved", 30.0, 8),
           _record("lift-step-02-hourglass", "solved", 12.0, 20, verified=False),
           _record("lift-step-03-rectangle", "timeout", 60.0, 40,
                   message="time limit of 60 s reached")]


def test_a_class_row_counts_only_verified_solutions_and_lists_every_failure() -> None:
    row = summarise_class("lift-step", RECORDS)
    assert (row.runs, row.successes, row.success_rate) == (4, 2, 0.5)
    assert row.solved_median_s == 20.0 and row.solved_cto_calls_median == 6.0
    assert row.cto_calls_median == 14.0
    assert dict(row.statuses) == {"solved": 2, "solved, not verified": 1, "timeout": 1}
    assert [(f.scenario, f.status) for f in row.failures] == [
        ("lift-step-02-hourglass", "solved"), ("lift-step-03-rectangle", "timeout")]


def test_the_class_is_the_start_of_the_name() -> None:
    assert class_of("gap-traversal-04-t") == "gap-traversal"
    assert class_of("gap-sagittal-00-hourglass") == "gap-sagittal"
    assert class_of("peg-in-wall") == "other"


def test_the_report_names_each_failure_with_its_cause() -> None:
    result = SuiteResult({"cores": 2, "cpu": "x", "python": "3.11", "highs": "1", "pyomo": "6"},
                         SuiteSettings(files=("a",)), tuple(RECORDS),
                         (summarise_class("lift-step", RECORDS),))
    text = suite_markdown(result)
    assert "| lift-step | 4 | 2 | 50 % | 20.0 | 14 (6) |" in text
    assert "lift-step-03-rectangle (seed 0): timeout: time limit of 60 s reached" in text
    assert "lift-step-02-hourglass (seed 0): solved, NOT verified" in text
    assert json.loads(json.dumps(result.as_dict()))["classes"][0]["success_rate"] == 0.5


def _capture(monkeypatch: pytest.MonkeyPatch, name: str) -> dict[str, Any]:
    seen: dict[str, Any] = {}

    def fake(settings: Any, on_event: Any = None) -> Any:
        seen["settings"] = settings
        raise SystemExit(0)
    monkeypatch.setattr(f"vimiqp.cli.bench.{name}", fake)
    return seen


def test_suite_defaults_are_60_s_seed_0_and_every_generated_file(
        monkeypatch: pytest.MonkeyPatch) -> None:
    seen = _capture(monkeypatch, "run_suite")
    monkeypatch.chdir(SCENARIOS.parent)
    CliRunner().invoke(cli, ["bench", "--suite", "generated", "-q"])
    settings = seen["settings"]
    assert settings.time_limit == 60.0 and settings.seeds == (0,) and settings.jobs == 2
    assert settings.files == tuple(f"scenarios/generated/{p.name}"
                                   for p in sorted(GENERATED.glob("*.yaml")))


def test_bench_without_suite_keeps_its_defaults(monkeypatch: pytest.MonkeyPatch) -> None:
    seen = _capture(monkeypatch, "run_bench")
    monkeypatch.chdir(SCENARIOS.parent)
    CliRunner().invoke(cli, ["bench", "-q"])
    settings = seen["settings"]
    assert (settings.repeat, settings.time_limit) == (3, 40.0)
    assert settings.files == tuple(f"scenarios/{p.name}" for p in sorted(SCENARIOS.glob("*.yaml")))


@pytest.mark.slow
def test_a_generated_task_is_planned_verified_and_tabled(tmp_path: Path) -> None:
    task = GENERATED / "push-floor-02-rectangle.yaml"
    result = CliRunner().invoke(cli, ["bench", "--suite", "generated", str(task), "-j", "1",
                                      "--out", str(tmp_path), "-q"])
    assert result.exit_code == 0, result.output
    report = json.loads((tmp_path / "suite-generated" / "results.json").read_text())
    assert report["classes"][0]["task_class"] == "push-floor"
    assert (report["successes"], report["runs"]) == (1, 1)
    assert (tmp_path / "suite-generated" / "runs" / "push-floor-02-rectangle-s0"
            / "plan.json").is_file()
