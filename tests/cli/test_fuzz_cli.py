"""Property test (issue #14, "no crash on any input"): mutated inputs never crash the CLI.

The shipped scenarios and a hand-built plan file are mutated (keys deleted, wrong types,
NaN, inf and huge numbers, degenerate and self-intersecting polygons, poses outside the
world or in its walls, unknown and duplicate keys, non-UTF-8 bytes, empty files, alias
bombs, deep nesting) and fed to ``validate``, ``plan``, ``verify`` and ``render``; the
flags get bad values too. Every run must exit 0, 1 or 2 within its limit, print no
traceback, and on bad input print one line naming the file and the key (click's own usage
errors keep click's format). The examples are derandomised: a failure reproduces.
"""

from __future__ import annotations

import json
import math
import re
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
import yaml
from click.testing import CliRunner, Result
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.paths import ROOT
from tests.synthetic_plans import block_carried
from vimiqp.cli.main import cli
from vimiqp.planfile import plan_to_dict
from vimiqp.scenario.yaml_lines import load_mapping

pytestmark = pytest.mark.slow  # about 25 s: in make test (CI), not in make test-fast
SCENARIOS = {p.name: p.read_text(encoding="utf-8")
             for p in sorted((ROOT / "scenarios").glob("*.yaml"))}
BASE = settings(derandomize=True, deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
VALIDATE_LIMIT_S = 10.0  # validate reads one file; anything near this is a hang
PLAN_TIME_LIMIT = 2  # --time-limit of the planned examples
PLAN_LIMIT_S = PLAN_TIME_LIMIT + 25.0  # + imports, roadmap, verification and writing
VERIFY_LIMIT_S = 20.0
RENDER_LIMIT_S = 40.0

BOMB = "".join(f"{c}: &{c} [{', '.join([f'*{p}'] * 9) if p else 'lol'}]\n"
               for p, c in zip(["", *"abcdefgh"], "abcdefghi", strict=True))
BAD_VALUES: list[Any] = [
    None, True, "abc", "", [], {}, {"a": 1}, [1], [1, 2], [[[[1]]]], math.nan, math.inf,
    -math.inf, 1e300, -1e300, 1e308, 10**400, 2**63, 10**12, 0, -1, 1e-9, 1e-300, "a" * 300,
    [[0, 0], [0, 0], [1, 1]],  # repeated vertex
    [[0, 0], [1, 1], [2, 2]],  # collinear: zero area
    [[0, 0], [1, 1], [1, 0], [0, 1]],  # self-intersecting bow tie
    [[0, 0], [1e300, 0], [0, 1e300]], [[0, 0], [math.nan, 0], [0, 1]],
    [[0, 0], [1e-9, 0], [0, 1e-9]],  # tiny
    [50.0, 50.0, 0.0],  # pose far outside the world
    [0.0, -0.3, 0.0],  # pose in the floor
    [0.0, 0.05, 0.0], [0.0, 0.3, 1e300], [math.nan, 0.0, 0.0], [1e300, 1e300, 0.0],
]


# --- shared helpers ------------------------------------------------------------------------

def plain(value: Any) -> Any:
    """vimiqp's YAML data (dict/list subclasses with lines) as plain dicts and lists."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [plain(v) for v in value]
    return value


def paths(data: Any, prefix: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    """Every key path into nested dicts and lists."""
    items = data.items() if isinstance(data, dict) else (
        enumerate(data) if isinstance(data, list) else ())
    for key, value in items:
        yield (*prefix, key)
        yield from paths(value, (*prefix, key))


def mutate(data: Any, path: tuple[Any, ...], op: str, value: Any) -> Any:
    """A deep copy of ``data`` with ``path`` deleted, replaced or given an unknown key."""
    data = json.loads(json.dumps(data, allow_nan=True))  # a deep copy
    parent = data
    for key in path[:-1]:
        parent = parent[key]
    if op == "delete":
        del parent[path[-1]]
    elif op == "unknown" and isinstance(parent, dict):
        parent[f"{path[-1]}x"] = value
    else:
        parent[path[-1]] = value
    return data


def run(args: list[str]) -> tuple[Result, float]:
    started = time.perf_counter()
    result = CliRunner().invoke(cli, args)
    return result, time.perf_counter() - started


def assert_clean(result: Result, elapsed: float, limit: float, file: str | None) -> None:
    """Exit 0, 1 or 2 in time, no traceback; bad input is click's usage error or one
    ``[vimiqp: ]FILE[:LINE]: KEY: problem`` line (one per file for validate)."""
    output = result.output
    assert elapsed < limit, f"ran {elapsed:.1f} s (limit {limit} s)"
    assert result.exit_code in (0, 1, 2), (result.exit_code, output[-2000:])
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        repr(result.exception), output[-2000:])
    assert "Traceback" not in output and "crashed" not in output, output[-2000:]
    if result.exit_code != 2:
        return
    lines = result.stderr.splitlines()
    if lines and lines[0].startswith("Usage:"):  # click's own format
        assert any(line.startswith("Error: ") for line in lines), result.stderr
        return
    assert len(lines) == 1, result.stderr
    if file is not None:
        pattern = rf"(vimiqp: )?{re.escape(file)}(:\d+)?: [^ :][^:]*: \S.*"
        assert re.fullmatch(pattern, lines[0]), lines[0]


@pytest.fixture(scope="session")
def fuzz_dir() -> Iterator[Path]:
    with tempfile.TemporaryDirectory(prefix="vimiqp-fuzz-") as folder:
        yield Path(folder)


# --- scenario files ------------------------------------------------------------------------

BASES = {name: plain(load_mapping(text, name, "a scenario")) for name, text in SCENARIOS.items()}
PATHS = {name: list(paths(data)) for name, data in BASES.items()}


def _text_mutations(text: str) -> st.SearchStrategy[bytes]:
    raw = text.encode()
    return st.one_of(
        st.just(b""), st.just(b"   \n# nothing\n"),
        st.integers(0, len(raw)).map(lambda k: raw[:k]),  # truncated
        st.integers(0, len(raw)).map(lambda k: raw[:k] + b"\xff\xfe\xc3" + raw[k:]),
        st.just(raw + b"name: twice\n"),  # a duplicate key
        st.just(raw + b"\nplanner:\n  slices: 3\n"),  # a duplicate block
        st.just(BOMB.encode() + raw),
        st.just(raw.replace(b"plane:", b"plane: &p [*p]\nx:", 1)),
        st.just(raw.replace(b"name:", b"name: " + b"[" * 5000 + b"]" * 5000 + b"\nx:", 1)),
        st.just(raw.replace(b"plane:", b"description: !!float abc\nplane:", 1)),
        st.just(raw.replace(b"plane:", b"description: !!int 1x\nplane:", 1)),
        st.just(raw + b"\n[1, 2]: 3\n"),  # an unhashable key
        st.just(raw + b"\n---\nname: second\n"),  # two documents
    )


@st.composite
def scenario_bytes(draw: Callable[..., Any]) -> tuple[str, bytes]:
    """(shipped file name, mutated file content)."""
    name = draw(st.sampled_from(sorted(SCENARIOS)))
    if draw(st.integers(0, 4)) == 0:
        return name, draw(_text_mutations(SCENARIOS[name]))
    path = draw(st.sampled_from(PATHS[name]))
    op = draw(st.sampled_from(["delete", "replace", "replace", "unknown"]))
    value = draw(st.one_of(
        st.sampled_from(BAD_VALUES),
        st.floats(allow_nan=True, allow_infinity=True),
        st.integers(-(10**30), 10**30),
        st.lists(st.lists(st.floats(-2, 2), min_size=2, max_size=2), max_size=6),
        st.lists(st.floats(-1e6, 1e6), min_size=3, max_size=3),
    ))
    data = mutate(BASES[name], path, op, value)
    return name, yaml.safe_dump(data, sort_keys=False, allow_unicode=True).encode()


def _write(folder: Path, stem: str, content: bytes, suffix: str) -> Path:
    path = folder / f"{stem}{suffix}"
    path.write_bytes(content)
    return path


@settings(BASE, max_examples=220)
@given(case=scenario_bytes())
def test_validate_never_crashes(case: tuple[str, bytes], fuzz_dir: Path) -> None:
    name, content = case
    path = _write(fuzz_dir, "mutated", content, ".yaml")
    result, elapsed = run(["validate", str(path)])
    assert_clean(result, elapsed, VALIDATE_LIMIT_S, str(path))


EDGE_EDITS: list[tuple[tuple[str, ...], Any]] = [  # valid values at the documented limits
    (("object", "mass"), 1e-3), (("object", "mass"), 1e3), (("planner", "slices"), 360),
    (("planner", "dt"), 10), (("planner", "max_samples"), 1),
    (("planner", "mccormick_segments"), 100), (("fingers", "count"), 4),
    (("friction", "finger"), 0), (("friction", "environment"), 2),
]


@st.composite
def edge_scenario_bytes(draw: Callable[..., Any]) -> tuple[str, bytes]:
    """block-pivot with one value at a documented limit: valid, so it is planned."""
    path, value = draw(st.sampled_from(EDGE_EDITS))
    data = mutate(BASES["block-pivot.yaml"], path, "replace", value)
    return "block-pivot.yaml", yaml.safe_dump(data, sort_keys=False).encode()


@settings(BASE, max_examples=8)
@given(case=st.one_of(scenario_bytes(), edge_scenario_bytes()))
def test_plan_never_crashes(case: tuple[str, bytes], fuzz_dir: Path) -> None:
    name, content = case
    path = _write(fuzz_dir, "mutated-plan", content, ".yaml")
    result, elapsed = run(["plan", str(path), "--time-limit", str(PLAN_TIME_LIMIT),
                           "--no-render", "-q", "--out", str(fuzz_dir / "out")])
    assert_clean(result, elapsed, PLAN_LIMIT_S, str(path))


# --- plan files ----------------------------------------------------------------------------

PLAN = plan_to_dict(block_carried())
PLAN_PATHS = list(paths(PLAN))
PLAN_TEXT = json.dumps(PLAN)


@st.composite
def plan_bytes(draw: Callable[..., Any]) -> bytes:
    """A mutated plan file."""
    if draw(st.integers(0, 4)) == 0:
        raw = PLAN_TEXT.encode()
        return draw(st.one_of(
            st.just(b""), st.integers(0, len(raw)).map(lambda k: raw[:k]),
            st.integers(0, len(raw)).map(lambda k: raw[:k] + b"\xff\xfe" + raw[k:]),
            st.just(b"[" * 100_000 + b"]" * 100_000),
            st.just(raw.replace(b'"steps"', b'"steps": ' + b"[" * 5000 + b"]" * 5000
                                + b', "x"', 1)),
            st.just(b'{"format": "vimiqp.plan/1", "node_path": [' + b"9" * 5000 + b"]}"),
        ))
    path = draw(st.sampled_from(PLAN_PATHS))
    op = draw(st.sampled_from(["delete", "replace", "replace", "unknown"]))
    value = draw(st.one_of(st.sampled_from(BAD_VALUES),
                           st.floats(allow_nan=True, allow_infinity=True),
                           st.integers(-(10**20), 10**20)))
    return json.dumps(mutate(PLAN, path, op, value), allow_nan=True).encode()


@settings(BASE, max_examples=120)
@given(content=plan_bytes())
def test_verify_never_crashes(content: bytes, fuzz_dir: Path) -> None:
    path = _write(fuzz_dir, "mutated", content, ".json")
    result, elapsed = run(["verify", str(path)])
    assert_clean(result, elapsed, VERIFY_LIMIT_S, str(path))


@settings(BASE, max_examples=6)
@given(content=plan_bytes())
def test_render_never_crashes(content: bytes, fuzz_dir: Path) -> None:
    path = _write(fuzz_dir, "mutated-render", content, ".json")
    result, elapsed = run(["render", str(path), "--fps", "2", "--out",
                           str(fuzz_dir / "render")])
    assert_clean(result, elapsed, RENDER_LIMIT_S, str(path))


# --- flags -----------------------------------------------------------------------------------

BAD_FLAG_VALUES = ["-1", "0", "nan", "inf", "-inf", "1e309", "abc", "", "4294967296",
                   "99999999999999999999999", "1e7", "0x10", "1.5"]


@st.composite
def command_lines(draw: Callable[..., Any]) -> list[str]:
    """A subcommand with one flag given a bad (or borderline) value. The scenario is an
    invalid file, so a flag that passes ends in a quick exit 2, never a long plan."""
    bad_scenario = str(ROOT / "tests" / "data" / "bad" / "bad-name.yaml")
    plan_file = str(ROOT / "tests" / "data" / "bad" / "empty.yaml")
    value = draw(st.sampled_from(BAD_FLAG_VALUES))
    return draw(st.sampled_from([
        ["plan", bad_scenario, "--seed", value],
        ["plan", bad_scenario, "--time-limit", value],
        ["batch", bad_scenario, "--seed", value, "-q", "--no-render"],
        ["batch", bad_scenario, "--time-limit", value, "-q", "--no-render"],
        ["batch", bad_scenario, "--jobs", value, "-q", "--no-render"],
        ["contacts", bad_scenario, bad_scenario, "--time-limit", value],
        ["render", plan_file, "--fps", value],
    ]))


@settings(BASE, max_examples=40)
@given(args=command_lines())
def test_flags_never_crash(args: list[str], fuzz_dir: Path) -> None:
    if args[0] == "batch":
        args = [*args, "--out", str(fuzz_dir / "batch")]
    result, elapsed = run(args)
    assert_clean(result, elapsed, VALIDATE_LIMIT_S, None)
