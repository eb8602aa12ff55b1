"""The contact level's rejection rate with and without the quasi-static screen (issue #17).

Run on the output folder of a sweep that swept ``planner.screen_knots``::

    vimiqp batch scenarios/*.yaml scenarios/yumi/*.yaml --seeds 0-2 --time-limit 60 \\
        --no-render -j 1 --set planner.screen_knots=true,false --out OUT
    .venv/bin/python benchmarks/screen_rates.py OUT

prints one Markdown row per scenario and setting, then the totals: runs, solved and
verified, contact calls, contact calls that ended rejected (every ``contact optimisation
...`` rejection of ``stats.rejections``: infeasible, inexact, work limit, error) and their
share of the calls (the rejection rate), motions screened out, slower retries (passed),
knots screened and the screen's time per knot (ms). Reads only the plan files.
"""

from __future__ import annotations

import json
import sys
from collections import defaultdict
from pathlib import Path
from typing import Any

SETTING = "planner.screen_knots="


def _row(plan: dict[str, Any]) -> dict[str, float]:
    stats = plan["stats"]
    screen = stats.get("screen") or {}
    rejected = sum(v for k, v in stats.get("rejections", {}).items()
                   if k.startswith("contact optimisation"))
    verified = bool(stats.get("verification", {}).get("passed"))
    return {"runs": 1, "solved": int(plan["status"] == "solved" and verified),
            "calls": stats.get("cto_calls", 0), "rejected": rejected,
            "screened_out": screen.get("motions_screened_out", 0),
            "retimed": screen.get("motions_retimed", 0),
            "retimed_passed": screen.get("retimed_motions_passed", 0),
            "knots": screen.get("knots_screened", 0),
            "screen_s": screen.get("screen_time_s", 0.0)}


def collect(out: Path) -> dict[tuple[str, str], dict[str, float]]:
    """Sums per (scenario, screen setting) over the seeds."""
    sums: dict[tuple[str, str], dict[str, float]] = defaultdict(lambda: defaultdict(float))
    for path in sorted(out.glob("*/*/plan.json")):
        label = path.parent.name
        if SETTING not in label:
            continue
        setting = label.split(SETTING)[1].split("_")[0]
        for key, value in _row(json.loads(path.read_text(encoding="utf-8"))).items():
            sums[(path.parent.parent.name, setting)][key] += value
    return sums


def table(sums: dict[tuple[str, str], dict[str, float]]) -> str:
    lines = ["| task | screen | runs | solved & verified | contact calls | rejected calls "
             "| rejection rate | screened out | retimed (passed) | knots | ms per knot |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    totals: dict[tuple[str, str], dict[str, float]] = defaultdict(lambda: defaultdict(float))
    for (task, setting), s in sorted(sums.items(), key=_order):
        lines.append(_line(task, setting, s))
        group = "YuMi variants" if task.endswith("-yumi") else "paper tasks"
        for key, value in s.items():
            totals[(group, setting)][key] += value
            totals[("all", setting)][key] += value
    for (group, setting), s in sorted(totals.items(), key=_order):
        lines.append(_line(f"**{group}**", setting, s))
    return "\n".join(lines)


def _order(item: tuple[tuple[str, str], Any]) -> tuple[str, bool]:
    (task, setting), _ = item
    return task, setting != "true"


def _line(task: str, setting: str, s: dict[str, float]) -> str:
    rate = f"{100 * s['rejected'] / s['calls']:.0f} %" if s["calls"] else "-"
    per_knot = f"{1e3 * s['screen_s'] / s['knots']:.1f}" if s["knots"] else "-"
    return (f"| {task} | {'on' if setting == 'true' else 'off'} | {s['runs']:.0f} "
            f"| {s['solved']:.0f} | {s['calls']:.0f} | {s['rejected']:.0f} | {rate} "
            f"| {s['screened_out']:.0f} | {s['retimed']:.0f} ({s['retimed_passed']:.0f}) "
            f"| {s['knots']:.0f} | {per_knot} |")


if __name__ == "__main__":
    print(table(collect(Path(sys.argv[1] if len(sys.argv) > 1 else "outputs"))))
