"""The cases fuzzing found (issue #14, item 4): each gives one clear line and exit 2 (bad
input) or exit 1 naming the failed level, never a traceback, a hang or a wrong verdict."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import pytest
from click.testing import CliRunner, Result

from tests.paths import ROOT
from tests.synthetic_plans import block_carried, finger_outside_cone
from vimiqp.cli.contacts import read_motion
from vimiqp.cli.main import cli
from vimiqp.errors import MotionFileError, ScenarioError
from vimiqp.options import PlannerOptions
from vimiqp.planfile import plan_to_dict, write_plan
from vimiqp.scenario.reader import load_scenario
from vimiqp.scenario.yaml_lines import show

PEG = (ROOT / "scenarios" / "peg.yaml").read_text(encoding="utf-8")
BOMB = "".join(f"{c}: &{c} [{', '.join([f'*{p}'] * 9) if p else 'lol'}]\n"
               for p, c in zip(["", *"abcdefgh"], "abcdefghi", strict=True))


def run(*args: str) -> Result:
    return CliRunner().invoke(cli, list(args))


def one_line(result: Result, code: int = 2) -> str:
    """The single stderr line of a run that must exit ``code`` without a traceback."""
    assert result.exit_code == code, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert "Traceback" not in result.output
    (line,) = result.stderr.splitlines()
    return line


def peg_with(tmp_path: Path, old: str, new: str, name: str = "s.yaml") -> Path:
    assert old in PEG
    path = tmp_path / name
    path.write_text(PEG.replace(old, new, 1), encoding="utf-8")
    return path


def no_planning(monkeypatch: pytest.MonkeyPatch) -> None:
    """Fail the test if the planner is called."""
    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("the planner ran")
    monkeypatch.setattr("vimiqp.search.forward.plan", refuse)


# --- hangs -------------------------------------------------------------------------------

def test_alias_bomb_is_refused_quickly(tmp_path: Path) -> None:
    path = tmp_path / "bomb.yaml"
    path.write_text(BOMB + PEG, encoding="utf-8")
    started = time.perf_counter()
    line = one_line(run("validate", str(path)))
    assert time.perf_counter() - started < 5
    assert ": <yaml>: expands to more than" in line


def test_show_is_bounded_for_shared_values() -> None:
    value: list[object] = ["lol"]
    for _ in range(40):  # 10^40 leaves if expanded
        value = [value] * 10
    started = time.perf_counter()
    text = show(value)
    assert time.perf_counter() - started < 1 and len(text) <= 80


def test_verify_of_a_huge_theta_is_malformed(tmp_path: Path) -> None:
    data = plan_to_dict(block_carried())
    data["steps"][3]["pose"][2] = 1e300
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(data))
    assert "steps[3].pose: expected a finite number within" in one_line(run("verify", str(path)))


@pytest.mark.parametrize(("theta", "words"), [
    (1e8, "rule 2 (penetration at every step: 14142135697 sweep checks needed, more than"),
    (200.0, "rule 2 (penetration at between steps 2 and 3: moves too far to sweep"),
])
def test_verify_sweep_is_capped(tmp_path: Path, theta: float, words: str) -> None:
    data = plan_to_dict(block_carried())
    data["steps"][3]["pose"][2] = theta  # readable, but too far to sweep
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(data))
    started = time.perf_counter()
    line = one_line(run("verify", str(path)), code=1)
    assert time.perf_counter() - started < 20
    assert words in line


@pytest.mark.parametrize(("row", "words"), [
    ("1e300,0.3,0", "the world's bounds"), ("nan,0.3,0", "finite numbers"),
    ("0.35,0.3,1e300", "theta within"),
])
def test_motion_rows_are_checked(tmp_path: Path, row: str, words: str) -> None:
    path = tmp_path / "motion.csv"
    path.write_text(f"x,y,theta\n0.35,0.3,0\n{row}\n0.65,0.6,-1.5707963267948966\n")
    scenario = load_scenario(ROOT / "scenarios" / "peg.yaml")
    with pytest.raises(MotionFileError, match=f"motion.csv:3: .*{words}"):
        read_motion(path, scenario)


# --- tracebacks --------------------------------------------------------------------------

@pytest.mark.parametrize("command", ["plan", "verify", "contacts"])
def test_non_utf8_files_are_bad_input(tmp_path: Path, command: str) -> None:
    path = tmp_path / "latin1.txt"
    path.write_bytes(b"name: caf\xe9\n")
    scenario = str(ROOT / "scenarios" / "peg.yaml")
    args = {"plan": [str(path)], "verify": [str(path)], "contacts": [scenario, str(path)]}
    line = one_line(run(command, *args[command], "--out" if command != "verify" else "-q",
                        *([str(tmp_path / "out")] if command != "verify" else [])))
    assert line.startswith(f"vimiqp: {path}: ") and "expected UTF-8 text" in line


@pytest.mark.parametrize(("flag", "value"), [
    ("--seed", "-1"), ("--time-limit", "nan"), ("--time-limit", "inf"),
    ("--seed", str(2**40)), ("--time-limit", "1e7"), ("--bound", "0"), ("--bound", "2.5"),
])
def test_bad_flags_are_click_usage_errors(flag: str, value: str) -> None:
    result = run("plan", str(ROOT / "scenarios" / "peg.yaml"), flag, value)
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "Usage:" in result.stderr and f"Invalid value for '{flag}'" in result.stderr


@pytest.mark.parametrize(("old", "new", "key"), [
    ("name: peg-in-wall", "name: " + "a" * 300, "name"),
    ("[1, 0.5], [1, 0.701]", "[1e300, 0.5], [1e300, 0.701]", "environment.boundary[0]"),
    ("dt: 0.1", "dt: 1e308", "planner.dt"),
    ("slices: 7", "slices: 1000000000000", "planner.slices"),
    ("mccormick_segments: 12", "mccormick_segments: 100000", "planner.mccormick_segments"),
    ("mass: 0.1", "mass: 1" + "0" * 400, "object.mass"),
    ("mass: 0.1", "mass: 1e-9", "object.mass"),
    ("plane: sagittal", "plane: " + "[" * 5000 + "]" * 5000, "<yaml>"),
    ("plane: sagittal", "plane: &p [*p]", "<yaml>"),
    ("mass: 0.1", "mass: !!float abc", "<yaml>"),
    ("[[0.1, 0.3], [-0.1, 0.3], [-0.1, -0.3], [0.1, -0.3]]",
     "[[0, 0], [1e300, 0], [0, 1e300]]", "object.vertices[1]"),
])
def test_bad_scenarios_are_one_line_for_plan(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                             old: str, new: str, key: str) -> None:
    no_planning(monkeypatch)
    path = peg_with(tmp_path, old, new)
    line = one_line(run("plan", str(path), "--out", str(tmp_path / "out")))
    assert line.startswith(f"vimiqp: {path}") and f": {key}: " in line


def test_planner_options_bound_their_sizes() -> None:
    for name, value in (("slices", 10**12), ("max_samples", 10**6), ("seed", -1),
                        ("mccormick_segments", 10**4), ("dt", 1e308)):
        with pytest.raises(ValueError, match=f"planner.{name}: expected"):
            PlannerOptions().with_overrides(**{name: value})


def test_out_naming_a_file_is_refused_before_planning(tmp_path: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    no_planning(monkeypatch)
    (tmp_path / "taken").write_text("")
    line = one_line(run("plan", str(ROOT / "scenarios" / "peg.yaml"), "--out",
                        str(tmp_path / "taken")))
    assert "expected an output folder" in line or "cannot be created" in line


def test_out_where_plan_json_is_a_folder_is_refused_before_planning(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    no_planning(monkeypatch)
    (tmp_path / "peg-in-wall" / "plan.json").mkdir(parents=True)
    line = one_line(run("plan", str(ROOT / "scenarios" / "peg.yaml"), "--out", str(tmp_path)))
    assert "plan.json: is a folder" in line


def test_out_that_cannot_be_created_is_refused(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    no_planning(monkeypatch)
    line = one_line(run("plan", str(ROOT / "scenarios" / "peg.yaml"), "--out",
                        "/proc/vimiqp-cannot-be-here"))
    assert "the output folder cannot be created" in line


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into a read-only folder")
def test_read_only_out_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    no_planning(monkeypatch)
    (tmp_path / "peg-in-wall").mkdir()
    (tmp_path / "peg-in-wall").chmod(0o555)
    line = one_line(run("plan", str(ROOT / "scenarios" / "peg.yaml"), "--out", str(tmp_path)))
    assert "not writable" in line


@pytest.mark.parametrize(("node_path", "words"), [
    ('["a"]', "node_path[0]: expected a whole number"),
    ("[1.5]", "node_path[0]: expected a whole number"),
    ("[-1]", "node_path[0]: expected a whole number"),
    ("[null]", "node_path[0]: expected a whole number"),
    ('"x"', "node_path: expected a list"),
])
def test_bad_node_path_is_malformed(tmp_path: Path, node_path: str, words: str) -> None:
    data = plan_to_dict(block_carried())
    text = json.dumps(data).replace('"node_path": []', f'"node_path": {node_path}')
    path = tmp_path / "plan.json"
    path.write_text(text)
    assert words in one_line(run("verify", str(path)))


def test_deeply_nested_plan_is_malformed(tmp_path: Path) -> None:
    path = tmp_path / "plan.json"
    path.write_text("[" * 100_000 + "]" * 100_000)
    assert ": <json>: nested too deeply" in one_line(run("verify", str(path)))


# --- errors that say what is wrong -------------------------------------------------------

def test_batch_of_bad_files_prints_each_line(tmp_path: Path) -> None:
    first = peg_with(tmp_path, "mass: 0.1", "mass: -1", "a.yaml")
    second = peg_with(tmp_path, "dt: 0.1", "dt: 1e308", "b.yaml")
    result = run("batch", str(first), str(second), "-q", "--no-render", "--out",
                 str(tmp_path / "out"))
    assert result.exit_code == 2
    lines = result.stderr.splitlines()
    assert any(line.startswith(f"{first}:") and "object.mass" in line for line in lines)
    assert any(line.startswith(f"{second}:") and "planner.dt" in line for line in lines)


def test_scenario_error_for_bad_geometry_names_the_key() -> None:
    text = PEG.replace("[[0.1, 0.3], [-0.1, 0.3], [-0.1, -0.3], [0.1, -0.3]]",
                       "[[0, 0], [1000, 0], [0, 1e-300]]")
    with pytest.raises(ScenarioError, match="object.vertices"):
        from vimiqp.scenario.checks import parse_scenario
        parse_scenario(text, "s.yaml")


# --- verdicts ----------------------------------------------------------------------------

def test_a_plan_failing_verification_is_not_solved(tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    broken = finger_outside_cone(block_carried())
    monkeypatch.setattr("vimiqp.search.forward.plan", lambda *args, **kwargs: broken)
    result = run("plan", str(ROOT / "scenarios" / "peg.yaml"), "--no-render", "-q",
                 "--out", str(tmp_path))
    line = one_line(result, code=1)
    assert "verification failed: rule " in line
    assert "unverified" in result.stdout and ": solved" not in result.stdout
    written = json.loads((tmp_path / "peg-in-wall" / "plan.json").read_text())
    assert written["message"].startswith("verification failed: rule ")


def test_plan_without_steps_is_malformed(tmp_path: Path) -> None:
    data = plan_to_dict(block_carried())
    del data["steps"]
    path = tmp_path / "plan.json"
    path.write_text(json.dumps(data))
    assert "steps: missing (a required key)" in one_line(run("verify", str(path)))


def test_written_plan_still_reads(tmp_path: Path) -> None:
    path = write_plan(block_carried(), tmp_path / "plan.json")
    assert run("verify", str(path)).exit_code == 0
