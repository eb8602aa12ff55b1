"""Rewrite tests/regression/baseline.json from a fresh run of every scenario in scenarios/.

Run it (``make regression-update``) after a deliberate change to the planner: the diff of
baseline.json then shows in review what the change did to each paper task.

A scenario is planned with ``DISCOVERY_LIMIT_S``; its status, steps, contact calls and
final objective are recorded with the time limit the regression test will give it:
``DISCOVERY_LIMIT_S`` when it finished (solved, no_path, infeasible, exhausted), ``TIMEOUT_LIMIT_S``
when it timed out (the search is seeded, so a plan that does not finish in 60 s does not
finish in 20 s either, and CI does not spend a minute to learn that again).
"""

from __future__ import annotations

import argparse
import logging
import platform
import sys
import tempfile
from importlib.metadata import version
from pathlib import Path
from typing import Any

from vimiqp.fileio import write_json_atomic
from vimiqp.runs.batch import BatchJob, BatchRow, run_batch

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
BASELINE = Path(__file__).resolve().parent / "baseline.json"
FORMAT = "vimiqp.regression/1"
SEED = 0
WORKERS = 2  # CI machines have 2 cores: two plans at a time halve the wall time
# Decisions depend only on the scenario, options and seed (the clock only ends a command),
# so the limit is generous: a loaded machine takes longer but plans the same.
DISCOVERY_LIMIT_S = 600.0  # the corridor took 270 s at a load of 5 on 2 cores
TIMEOUT_LIMIT_S = 20.0
# Stated tolerances of the comparison (tests/regression/test_scenarios.py): a value may
# differ by the larger of `rel` x baseline and `abs`. Steps and calls are exact; the final
# objective differs only by the rounding of a solver's floating point.
TOLERANCES: dict[str, dict[str, float]] = {
    "steps": {"rel": 0.0, "abs": 0},
    "cto_calls": {"rel": 0.0, "abs": 0},
    "objective": {"rel": 1e-6, "abs": 1e-9},
}


# The packages whose versions decide a plan: the baseline records them and the test refuses
# to compare plans made with other versions (a new pyomo changed the corridor's path).
PINNED_PACKAGES = ("pyomo", "highspy", "numpy", "scipy", "shapely")


def environment() -> dict[str, str]:
    """The Python and package versions of this run (constraints.txt pins them)."""
    return {"python": ".".join(platform.python_version_tuple()[:2]),
            **{name: version(name) for name in PINNED_PACKAGES}}


def scenario_files() -> list[Path]:
    """Every shipped scenario, sorted by file name."""
    return sorted(SCENARIOS.glob("*.yaml"))


def run(files: list[Path], limits: dict[str, float], out: Path) -> list[BatchRow]:
    """Plan ``files`` (no pictures) with the time limit of each file's stem (seconds)."""
    jobs = [BatchJob(file=str(f), out=str(out), seed=SEED, time_limit=limits[f.stem],
                     render=False) for f in files]
    # Longest limits first, so two workers finish together rather than one idling.
    order = sorted(range(len(jobs)), key=lambda i: -limits[files[i].stem])
    rows = run_batch([jobs[i] for i in order], WORKERS)
    by_file = {r.file: r for r in rows}
    return [by_file[j.file] for j in jobs]


def baseline_from_rows(files: list[Path], rows: list[BatchRow]) -> dict[str, Any]:
    """The baseline: per file stem, the expected outcome and the limit it is checked with.

    Only what the test compares is kept, so that a re-run of an unchanged planner gives an
    unchanged file (times and the counts of a timeout depend on the machine)."""
    entries: dict[str, Any] = {}
    for f, r in zip(files, rows, strict=True):
        entry: dict[str, Any] = {"scenario": r.scenario, "status": r.status}
        if r.status == "solved":
            entry.update(time_limit_s=DISCOVERY_LIMIT_S, steps=r.steps, cto_calls=r.cto_calls,
                         objective=r.objective,
                         verified=r.verified)
        else:
            entry["time_limit_s"] = TIMEOUT_LIMIT_S if r.status == "timeout" \
                else DISCOVERY_LIMIT_S
        entries[f.stem] = entry
    return {"format": FORMAT, "seed": SEED, "workers": WORKERS, "environment": environment(),
            "tolerances": TOLERANCES, "scenarios": entries}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=None,
                        help="where the plans go (default: a temporary folder)")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.WARNING)
    files = scenario_files()
    with tempfile.TemporaryDirectory() as tmp:
        rows = run(files, {f.stem: DISCOVERY_LIMIT_S for f in files}, args.out or Path(tmp))
    write_json_atomic(baseline_from_rows(files, rows), BASELINE)
    for f, r in zip(files, rows, strict=True):
        print(f"{f.name}: {r.status} steps {r.steps} contact calls {r.cto_calls} "
              f"({r.time_s or 0:.1f} s) {r.message}")
    print(f"wrote {BASELINE}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
