"""Parameter sweeps of ``vimiqp batch``: ``--set KEY=V1,V2,...`` and ``--seeds A-B``.

A sweep is the cross product of the scenario files, the values of every ``--set`` key (a
dotted scenario key, values in the file's units and YAML syntax) and the seeds. Each
variant is the file's YAML with the values put at their keys, checked by the scenario
checks themselves (``parse_scenario``) before anything is planned: a bad value is a
``SweepError`` naming the file, the ``--set`` key, what was expected and what was found.

Every run has its own folder, ``OUT/NAME/KEY=VALUE_..._seed=S`` (without ``--set`` and
``--seeds``: ``OUT/NAME``, as before), and an identity, ``run_key``: a hash of the effective
scenario and planner options (the seed among them) that ``--resume`` compares with the
``stats.run_key`` of a plan already in the folder (``vimiqp.runs.transfer``).

Nothing here prints.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from vimiqp.errors import ScenarioError, VimiqpError
from vimiqp.options import MAX_SEED, PlannerOptions
from vimiqp.runs.batch import BatchJob, Values, job_inputs
from vimiqp.scenario import Scenario
from vimiqp.scenario.checks import parse_scenario
from vimiqp.scenario.reader import load_scenario
from vimiqp.scenario.yaml_lines import load_mapping, show

__all__ = ["MAX_RUNS", "Sweep", "SweepError", "make_sweep", "parse_seeds", "parse_set", "run_key",
           "run_label", "sweep_jobs", "value_text", "variant_scenario"]

MAX_RUNS = 100_000  # runs of one batch: far beyond a day of planning on any cluster
MAX_LABEL = 100  # characters of a run's folder name made of its values
KEY_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*")
SAFE_LABEL = re.compile(r"[A-Za-z0-9._,=+-]+")
SEED_KEY = "seed"


class SweepError(VimiqpError):
    """A ``--set`` or ``--seeds`` option, or a variant it makes, is bad (exit 2, nothing
    runs): ``[FILE: ]--set KEY: what was expected (got VALUE)``."""


@dataclass(frozen=True)
class Sweep:
    """What to sweep: (dotted key, values) in the order given, and the seeds (None: the
    seed of ``--seed`` or of each scenario)."""

    sets: tuple[tuple[str, tuple[Any, ...]], ...] = ()
    seeds: tuple[int, ...] | None = None

    def swept(self, files: Sequence[str] = ()) -> tuple[str, ...]:
        """The keys with more than one value: ``scenario`` (several files), the ``--set``
        keys, ``seed``; the summary groups the runs by each."""
        keys = [key for key, values in self.sets if len(values) > 1]
        return ((("scenario",) if len(files) > 1 else ()) + tuple(keys)
                + ((SEED_KEY,) if self.seeds is not None and len(self.seeds) > 1 else ()))

    def settings(self) -> dict[str, Any]:
        """The sweep as the summary's settings record it."""
        return {"sets": {key: list(values) for key, values in self.sets},
                "seeds": None if self.seeds is None else list(self.seeds)}


def make_sweep(sets: Sequence[str], seeds: str | None) -> Sweep:
    """The sweep of ``--set`` options (each key once) and a ``--seeds`` option."""
    parsed = tuple(parse_set(text) for text in sets)
    keys = [key for key, _ in parsed]
    for key in keys:
        if keys.count(key) > 1:
            raise SweepError(f"--set {key}: given twice (list every value in one --set)")
    return Sweep(parsed, None if seeds is None else parse_seeds(seeds))


def parse_set(text: str) -> tuple[str, tuple[Any, ...]]:
    """``KEY=V1,V2,...`` -> (key, values). Values are YAML (``0.1``, ``1e-3``, ``abc``,
    ``[0.2, 0.1, 0]``), read like a scenario file's."""
    key, sep, listed = text.partition("=")
    key = key.strip()
    if not sep or not KEY_PATTERN.fullmatch(key):
        raise SweepError(f"--set: expected KEY=V1,V2,... with a dotted scenario key, e.g. "
                         f"friction.finger=0.1,0.2 (got {show(text)})")
    if key == "planner.seed":
        raise SweepError("--set planner.seed: sweep seeds with --seeds (e.g. --seeds 0-9)")
    try:
        values = (load_mapping(f"values: [{listed}]\n", "--set", "values") or {}).get("values")
    except ScenarioError:
        values = None
    if not isinstance(values, list) or not values:
        raise SweepError(f"--set {key}: expected one or more values V1,V2,... in YAML syntax "
                         f"(got {show(listed)})")
    plain = tuple(_plain(v) for v in values)
    seen: set[str] = set()
    for value in plain:
        if _identity(value) in seen:
            raise SweepError(f"--set {key}: the value {show(value)} is given twice")
        seen.add(_identity(value))
    return key, plain


def parse_seeds(text: str) -> tuple[int, ...]:
    """``0-9``, ``0,3,5-7`` -> the seeds, in the order given (each from 0 to MAX_SEED)."""
    expected = (f"--seeds: expected whole numbers or ranges like 0-9 or 0,3,5-7, from 0 to "
                f"{MAX_SEED}, each once (got {show(text)})")
    seeds: list[int] = []
    for part in text.split(","):
        match = re.fullmatch(r"\s*(\d{1,10})\s*(?:-\s*(\d{1,10})\s*)?", part)
        if match is None:
            raise SweepError(expected)
        lo = int(match.group(1))
        hi = int(match.group(2)) if match.group(2) is not None else lo
        if not lo <= hi <= MAX_SEED or len(seeds) + hi - lo >= MAX_RUNS:
            raise SweepError(expected)
        seeds.extend(range(lo, hi + 1))
    if len(set(seeds)) != len(seeds):
        raise SweepError(expected)
    return tuple(seeds)


def sweep_jobs(files: Sequence[str], sweep: Sweep, template: BatchJob) -> list[BatchJob]:
    """One job per run of the cross product files x ``--set`` values x seeds, each with its
    scenario variant read and checked, its folder and its ``run_key``. Raises SweepError
    (or another VimiqpError, e.g. a planner option out of range) before anything runs."""
    combos = list(itertools.product(*(values for _, values in sweep.sets)))
    seeds: Sequence[int | None] = sweep.seeds if sweep.seeds is not None else (None,)
    if len(files) * len(combos) * len(seeds) > MAX_RUNS:
        raise SweepError(f"the sweep has {len(files) * len(combos) * len(seeds)} runs "
                         f"(at most {MAX_RUNS})")
    labelled = bool(sweep.sets) or sweep.seeds is not None
    jobs: list[BatchJob] = []
    for file in files:
        raw = _raw_mapping(file) if sweep.sets else {}
        for combo in combos:
            sets = tuple(zip((key for key, _ in sweep.sets), combo, strict=True))
            scenario = variant_scenario(file, raw, sets) if sets else load_scenario(file)
            for seed in seeds:
                values: Values = sets + (((SEED_KEY, seed),) if seed is not None else ())
                job = dataclasses.replace(
                    template, file=file, scenario=scenario, values=values,
                    seed=template.seed if seed is None else seed)
                if labelled:
                    job = dataclasses.replace(job, out_is_folder=True, out=str(
                        Path(template.out) / scenario.name / run_label(values)))
                jobs.append(dataclasses.replace(job, run_key=run_key(*job_inputs(job,
                                                                                 scenario))))
    _check_folders(jobs)
    return jobs


def variant_scenario(file: str, raw: dict[str, Any], sets: Values) -> Scenario:
    """The scenario of ``file`` (its plain YAML mapping ``raw``) with each (dotted key,
    value) of ``sets`` put in, checked as a scenario file is."""
    data = json.loads(json.dumps(raw))  # a deep copy of plain data
    for key, value in sets:
        node = data
        parts = key.split(".")
        for depth, part in enumerate(parts[:-1]):
            child = node.get(part)
            if child is None:
                child = node[part] = {}
            if not isinstance(child, dict):
                raise SweepError(f"{file}: --set {key}: {'.'.join(parts[:depth + 1])} is not "
                                 f"a block of keys (got {show(child)})")
            node = child
        node[parts[-1]] = value
    text = yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    try:
        return parse_scenario(text, file)
    except ScenarioError as exc:
        raise _blame(exc, file, sets) from None


def _blame(exc: ScenarioError, file: str, sets: Values) -> SweepError:
    """The error of a variant, naming the ``--set`` key it comes from when there is one
    (the line numbers are those of the variant's text, not the file's: left out)."""
    for key, _ in sets:
        if exc.key == key or exc.key.startswith((key + ".", key + "[")) \
                or key.startswith(exc.key + "."):
            return SweepError(f"{file}: --set {key}: {exc.problem}")
    values = " ".join(f"{key}={value_text(value)}" for key, value in sets)
    return SweepError(f"{file}: {exc.key}: {exc.problem} (with --set {values})")


def run_key(scenario: Scenario, options: PlannerOptions) -> str:
    """The identity of a run: a hash of the effective scenario and planner options (the
    seed, time limit and solver among them); where the file was read and its free-text
    description do not count."""
    effective = dataclasses.replace(scenario, planner=options, source="", description="")
    text = json.dumps(dataclasses.asdict(effective), sort_keys=True, separators=(",", ":"),
                      allow_nan=False)
    return "sha256:" + hashlib.sha256(text.encode("utf-8")).hexdigest()


def run_label(values: Values) -> str:
    """The folder name of a run: ``friction.finger=0.1_object.mass=0.5_seed=3``; a value
    that makes no plain file name (or a name too long) gives ``run-HASH`` instead."""
    label = "_".join(f"{key}={value_text(value)}" for key, value in values)
    if len(label) <= MAX_LABEL and SAFE_LABEL.fullmatch(label) and label[0] != ".":
        return label
    digest = hashlib.sha256(json.dumps(values, sort_keys=True).encode("utf-8")).hexdigest()
    return f"run-{digest[:12]}"


def _check_folders(jobs: Sequence[BatchJob]) -> None:
    folders: dict[Path, BatchJob] = {}
    for job in jobs:
        folder = job.folder(job.name)
        if folder in folders:
            first, second = (value_text(dict(j.values)) for j in (folders[folder], job))
            raise SweepError(f"{job.file}: two runs would write the same folder {folder} "
                             f"({first} and {second})")
        folders[folder] = job


def value_text(value: Any) -> str:
    """A value as folder names, tables and messages show it (YAML-like, no spaces)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float | str):
        return str(value)
    if isinstance(value, list) and all(not isinstance(v, list | dict) for v in value):
        return ",".join(value_text(v) for v in value)
    return json.dumps(value, separators=(",", ":"))


def _plain(value: Any) -> Any:
    """YAML data as plain dicts, lists and scalars (no line-carrying subclasses)."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)  # JSON has no inf or NaN; the checks refuse the text instead
    if value is None or isinstance(value, bool | int | float | str):
        return value
    return str(value)  # a YAML timestamp: no scenario key takes one, the checks say so


def _identity(value: Any) -> str:
    return json.dumps(value, sort_keys=True)


def _raw_mapping(file: str) -> dict[str, Any]:
    """The plain YAML mapping of a scenario file that check_files has already read."""
    text = Path(file).read_text(encoding="utf-8")
    return dict(_plain(load_mapping(text, file, "a scenario mapping") or {}))
