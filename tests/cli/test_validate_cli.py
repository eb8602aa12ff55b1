"""``vimiqp validate``: one line per file, exit 0 if all are valid and 2 otherwise."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from tests.paths import BAD, ROOT
from vimiqp.cli.main import cli


def run(*args: str):
    return CliRunner().invoke(cli, ["validate", *args])


def test_shipped_scenarios_are_valid(scenario_paths):
    result = run(*map(str, scenario_paths))
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert len(lines) == len(scenario_paths) and not result.stderr
    assert f"ok  {ROOT / 'scenarios' / 'peg.yaml'}  (peg-in-wall, sagittal, 4 vertices)" in lines


@pytest.mark.parametrize(("stem", "key"), [
    ("typo-fricton", "fricton"), ("self-intersecting", "object.vertices"),
    ("start-penetrates", "start"), ("syntax-error", "<yaml>"), ("empty", "<file>"),
    ("missing-goal", "goal"), ("obstacle-outside", "environment.obstacles[0]"),
])
def test_bad_file_gives_one_line_and_exit_2(stem, key):
    path = BAD / f"{stem}.yaml"
    result = run(str(path))
    assert result.exit_code == 2
    (line,) = result.stderr.splitlines()
    assert line.startswith(str(path)) and f": {key}: " in line
    assert "Traceback" not in result.output and not result.stdout


def test_mixed_files_report_each_and_exit_2(scenario_paths):
    result = run(str(scenario_paths[0]), str(BAD / "typo-fricton.yaml"), "no/such/file.yaml")
    assert result.exit_code == 2
    assert result.stdout.startswith("ok  ")
    errors = result.stderr.splitlines()
    assert len(errors) == 2 and "did you mean 'friction'?" in errors[0]
    assert errors[1] == "no/such/file.yaml: <file>: cannot be read (No such file or directory)"


def test_binary_file_is_one_line(tmp_path):
    path = tmp_path / "blob.yaml"
    path.write_bytes(b"\xff\xfe\x00garbage")
    result = run(str(path))
    assert result.exit_code == 2 and len(result.stderr.splitlines()) == 1
    assert "Traceback" not in result.output


def test_no_file_is_a_usage_error():
    assert run().exit_code == 2


def _real(*args: str) -> subprocess.CompletedProcess[str]:
    exe = Path(sys.executable).parent / "vimiqp"
    command = [str(exe)] if exe.exists() else [sys.executable, "-c",
                                                  "from vimiqp.cli.main import cli; cli()"]
    return subprocess.run([*command, "validate", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=120, check=False)


@pytest.mark.slow
def test_real_command_on_the_shipped_scenarios():
    paths = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "scenarios").glob("*.yaml"))
    done = _real(*paths)
    assert done.returncode == 0, done.stderr
    assert "ok  scenarios/peg.yaml  (peg-in-wall, sagittal, 4 vertices)" in done.stdout


@pytest.mark.slow
@pytest.mark.parametrize(("stem", "key"), [("typo-fricton", "fricton"),
                                           ("start-penetrates", "start")])
def test_real_command_on_a_bad_file(stem, key):
    done = _real(str(BAD / f"{stem}.yaml"))
    assert done.returncode == 2
    (line,) = done.stderr.splitlines()
    assert f": {key}: " in line and "Traceback" not in done.stderr
