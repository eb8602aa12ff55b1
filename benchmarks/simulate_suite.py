"""Re-make the simulation table of docs/simulation.md: every plan of `make scenarios`,
executed in MuJoCo.

    python benchmarks/simulate_suite.py [--plans DIR] [--out DIR] [--jobs N]

Without ``--plans`` the scenarios (scenarios/*.yaml) are planned first, as `make scenarios`
does (seed 0, each scenario's own time limit, no pictures), into OUT/plans. Each solved
plan is then simulated twice: with the default options, and with the fingers' friction
1.5 times the plan's (``finger_friction_scale``), which tells a plan that fails only for
want of friction margin from one that fails for another reason. Writes OUT/suite.json
and OUT/suite.md (default OUT: outputs/simulation) and prints the Markdown: the commit
the plans come from, the machine and its load, and one row per plan. Times are measured,
never asserted.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from vimiqp.fileio import write_json_atomic, write_text_atomic  # noqa: E402
from vimiqp.planfile import read_plan  # noqa: E402
from vimiqp.simulate import Simulation, SimulationOptions, simulate_plan  # noqa: E402

WHAT_IF = 1.5  # finger friction scale of the second run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--plans", type=Path, default=None,
                        help="a folder of NAME/plan.json (a batch's output); default: plan now")
    parser.add_argument("--out", type=Path, default=ROOT / "outputs" / "simulation")
    parser.add_argument("--jobs", type=int, default=2, help="planning worker processes")
    args = parser.parse_args()
    commit = _git("rev-parse", "--short", "HEAD")
    plans = args.plans or _plan_all(args.out / "plans", args.jobs)
    rows = [_row(path) for path in sorted(plans.glob("*/plan.json"))]
    header = _header(commit, plans)
    markdown = header + "\n" + _table(rows) + "\n"
    write_json_atomic({"commit": commit, "plans": str(plans), "machine": _machine(),
                       "rows": rows}, args.out / "suite.json")
    write_text_atomic(markdown, args.out / "suite.md")
    print(markdown)


def _plan_all(folder: Path, jobs: int) -> Path:
    from vimiqp.runs.batch import BatchJob, run_batch

    files = sorted((ROOT / "scenarios").glob("*.yaml"))
    run_batch([BatchJob(file=str(f), out=str(folder), seed=0, render=False) for f in files],
              jobs)
    return folder


def _row(path: Path) -> dict[str, Any]:
    plan = read_plan(path)
    row: dict[str, Any] = {"scenario": plan.scenario, "status": plan.status,
                           "steps": len(plan.steps)}
    if plan.status != "solved" or not plan.steps:
        return row
    limit = plan.finger_max_force or 10.0
    load = os.getloadavg()[0]
    started = time.perf_counter()
    default = simulate_plan(plan, SimulationOptions(), limit, "plan")
    wall = time.perf_counter() - started
    margin = simulate_plan(plan, SimulationOptions(finger_friction_scale=WHAT_IF), limit, "plan")
    return row | {"duration_s": default.plan_duration_s, "wall_s": wall, "load": load,
                  "default": _figures(default), "friction_x1.5": _figures(margin)}


def _figures(sim: Simulation) -> dict[str, Any]:
    return {"passed": sim.passed, "final_cm": 100 * sim.final_position_error,
            "final_deg": sim.final_angle_error_deg, "worst_cm": 100 * sim.worst_tracking_error,
            "worst_step": sim.worst_tracking_step, "first": sim.first_divergence_step,
            "dropped": sim.dropped_step, "left_world": sim.left_world_step,
            "diagnosis": sim.diagnosis}


def _table(rows: list[dict[str, Any]]) -> str:
    lines = ["| plan | steps | plan s | sim s | final error | worst tracking (step) | "
             f"first > 1 cm | dropped | result | with finger mu x{WHAT_IF} |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    notes = []
    for r in rows:
        if "default" not in r:
            lines.append(f"| {r['scenario']} | {r['status']} | | | | | | | | |")
            continue
        d, m = r["default"], r["friction_x1.5"]
        lines.append(
            f"| {r['scenario']} | {r['steps']} | {r['duration_s']:.1f} | {r['wall_s']:.2f} | "
            f"{d['final_cm']:.1f} cm, {d['final_deg']:.1f} deg | "
            f"{d['worst_cm']:.1f} cm ({d['worst_step']}) | {_step(d['first'])} | "
            f"{_step(d['dropped'])} | {'pass' if d['passed'] else 'FAIL'} | "
            f"{m['final_cm']:.1f} cm, {m['final_deg']:.1f} deg, "
            f"{'pass' if m['passed'] else 'FAIL'} |")
        if d["diagnosis"]:
            notes.append(f"- {r['scenario']}: {d['diagnosis']}")
            if m["diagnosis"]:
                notes.append(f"  - with finger mu x{WHAT_IF}: {m['diagnosis']}")
    return "\n".join(lines + [""] + notes)


def _step(value: int | None) -> str:
    return "-" if value is None else str(value)


def _header(commit: str, plans: Path) -> str:
    m = _machine()
    return (f"Plans: {plans} (planned at commit {commit}). Machine: {m['cores']} cores, "
            f"{m['cpu']}, Python {m['python']}, MuJoCo {m['mujoco']}; load average "
            f"{m['load']:.1f} when the table was made. 'sim s' is the wall time of one "
            "simulation (model build and run, no picture).\n")


def _machine() -> dict[str, Any]:
    import mujoco

    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cores": os.cpu_count(), "cpu": cpu, "python": platform.python_version(),
            "mujoco": mujoco.__version__, "load": os.getloadavg()[0]}


def _git(*args: str) -> str:
    try:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


if __name__ == "__main__":
    main()
