"""Outputs of ``vimiqp bench``: the Markdown tables (timing against the paper, ablations,
complexity fits) and the complexity plot in the style of the paper's Fig. 9 (each counter
against the goal's SE(2) distance from the start, with its fitted line and slope; a second
row against the goal's distance along the path it was taken from, when known).

The tables are plain strings; matplotlib is imported only by the plot, on an Agg canvas.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from vimiqp.bench import COUNTERS, BenchResult, ScenarioSummary

COUNTER_LABELS = {"value_iterations": "value iterations $N_{VI}$",
                  "nodes_explored": "nodes explored $N_N$",
                  "cto_calls": "contact optimisations $N_{MIP}$",
                  "planning_time_s": "planning time (s)"}
SUCCESS_COLOUR = "#1f5fd6"
FAILURE_COLOUR = "#c0392b"


def _num(value: float | None, fmt: str = ".2f", none: str = "n/a") -> str:
    return none if value is None else format(value, fmt)


def _pct(value: float | None) -> str:
    return "n/a" if value is None else f"{100 * value:.0f}%"


def summary_markdown(summaries: Sequence[ScenarioSummary]) -> str:
    """The timing table against the paper: one row per scenario (times in seconds)."""
    head = ("| scenario | success | statuses | time median (min-max) s | solved median s "
            "| paper s | ours/paper | CTO build | CTO solve | steps | contact calls |")
    lines = [head, "|" + "---|" * 11]
    for s in summaries:
        statuses = ", ".join(f"{k} {v}" for k, v in s.statuses)
        spread = f"{_num(s.time_median_s)} ({_num(s.time_min_s)}-{_num(s.time_max_s)})"
        lines.append(
            f"| {s.scenario} | {s.successes}/{s.runs} | {statuses} | {spread} "
            f"| {_num(s.success_median_s)} | {_num(s.paper_s, 'g')} "
            f"| {_num(s.ratio, '.1f')}{'x' if s.ratio is not None else ''} "
            f"| {_pct(s.build_share)} | {_pct(s.solve_share)} | {_num(s.steps_median, 'g')} "
            f"| {_num(s.cto_calls_median, 'g')} |")
    return "\n".join(lines) + "\n"


def ablation_markdown(ablations: dict[str, Any]) -> str:
    """Each variant beside the default run of the same scenario and seed."""
    if not ablations:
        return "Ablations skipped.\n"
    lines = ["| variant | scenario | default: status, s | variant: status, s | "
             "time variant/default |", "|---|---|---|---|---|"]
    for r in ablations.get("rows", []):
        lines.append(
            f"| {r['variant']} | {r['scenario']} "
            f"| {r['default_status']}{'' if r['default_success'] else ' (x)'}, "
            f"{_num(r['default_time_s'], '.1f')} "
            f"| {r['variant_status']}{'' if r['variant_success'] else ' (x)'}, "
            f"{_num(r['variant_time_s'], '.1f')} | {_num(r['time_ratio'], '.2f')} |")
    for variant in ablations.get("variants", []):
        rows = [r for r in ablations["rows"] if r["variant"] == variant]
        lines.append(f"\n{variant}: success {sum(r['variant_success'] for r in rows)}/"
                     f"{len(rows)} against {sum(r['default_success'] for r in rows)}/"
                     f"{len(rows)} for the default (same seed).")
    if "random_order" in ablations:
        lines.append(f"\nrandom successor order: {ablations['random_order']}.")
    return "\n".join(lines) + "\n"


def complexity_markdown(complexity: dict[str, Any]) -> str:
    """The intermediate goals and the fitted lines of Fig. 9."""
    if not complexity or "skipped" in complexity:
        return f"Complexity analysis skipped. {complexity.get('skipped', '')}\n"
    lines = [f"Goals: {complexity['goals']} along the {complexity['scenario']} task "
             f"({complexity['goal_source']}); {complexity['successes']} solved and verified; "
             f"fitted on {complexity['fitted_on']}.", "",
             "| distance m | along path m | status | N_VI | N_N | N_MIP | time s |",
             "|---|---|---|---|---|---|---|"]
    for p in complexity["points"]:
        lines.append(f"| {p['distance']:.3f} | {_num(p.get('path_distance'), '.3f')} "
                     f"| {p['status']} | {p['value_iterations']} | {p['nodes_explored']} "
                     f"| {p['cto_calls']} | {_num(p['time_s'], '.1f')} |")
    for key, axis in (("fits", "SE(2) distance from the start"),
                      ("fits_along_path", "distance along the path")):
        if complexity.get(key):
            lines += ["", f"Fits against the {axis}:", ""] + _fit_table(complexity[key])
    return "\n".join(lines) + "\n"


def _fit_table(fits: dict[str, Any]) -> list[str]:
    lines = ["| counter | slope per m | intercept | R^2 | linear |", "|---|---|---|---|---|"]
    for name, fit in fits.items():
        if fit is None:
            lines.append(f"| {name} | n/a | n/a | n/a | n/a |")
            continue
        lines.append(f"| {name} | {fit['slope']:.3g} | {fit['intercept']:.3g} "
                     f"| {_num(fit['r2'], '.2f')} | {'yes' if fit['linear'] else 'no'} |")
    return lines


def machine_line(machine: dict[str, Any]) -> str:
    """One line naming the machine and the solver stack."""
    return (f"{machine['cores']} cores, {machine['cpu']}, Python {machine['python']}, "
            f"HiGHS {machine['highs']} (highspy), pyomo {machine['pyomo']}")


def results_markdown(result: BenchResult) -> str:
    """The whole results.md: machine, settings, timing table, ablations, complexity."""
    s = result.settings
    return "\n".join([
        "# vimiqp bench", "", f"Machine: {machine_line(result.machine)}.", "",
        f"Settings: {s.repeat} runs per scenario (seeds 0..{s.repeat - 1}), time limit "
        f"{s.time_limit:g} s per plan, {s.jobs} worker processes. Success = solved and "
        "verified; the time median and range cover every run (a timeout counts at its "
        "limit); ours/paper uses the median of the successful runs. CTO build/solve: median "
        "share of the planning time spent building / solving contact optimisations.", "",
        "## Timing against the paper", "", summary_markdown(result.summaries),
        "## Ablations (seed 0)", "", ablation_markdown(result.ablations),
        "## Complexity (Fig. 9)", "", complexity_markdown(result.complexity)])


def draw_complexity(complexity: dict[str, Any], path: Path, dpi: float = 110) -> Path:
    """Write the Fig. 9 style plot (PNG): one panel per counter and one for the time,
    against the distance from the start; a second row against the distance along the path
    when the results have it."""
    from vimiqp.render.style import new_figure, temporary_sibling

    names = (*COUNTERS, "planning_time_s")
    rows = [("distance", "fits", "SE(2) distance from the start (m)")]
    if complexity.get("fits_along_path"):
        rows.append(("path_distance", "fits_along_path", "SE(2) distance along the path (m)"))
    fig = new_figure(4.0 * len(names), 3.6 * len(rows), dpi)
    points = complexity.get("points", [])
    for row, (axis, key, xlabel) in enumerate(rows):
        for k, name in enumerate(names):
            ax = fig.add_subplot(len(rows), len(names), row * len(names) + k + 1)
            _draw_panel(ax, points, axis, name, complexity[key].get(name))
            ax.set_xlabel(xlabel)
            ax.set_ylabel(COUNTER_LABELS[name])
    fig.suptitle(f"Complexity on {complexity.get('scenario', '?')} "
                 f"(fitted on {complexity.get('fitted_on', '?')})", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.07 / len(rows)))
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_sibling(path)
    fig.savefig(tmp)
    os.replace(tmp, path)
    return path


def _draw_panel(ax: Any, points: Sequence[dict[str, Any]], axis: str, name: str,
                fit: dict[str, Any] | None) -> None:
    for success, colour, label in ((True, SUCCESS_COLOUR, "solved"),
                                   (False, FAILURE_COLOUR, "not solved")):
        sel = [p for p in points if p["success"] == success]
        ax.scatter([p[axis] for p in sel],
                   [float(p[name.replace("planning_", "")] or 0) for p in sel],
                   color=colour, marker="o" if success else "x", label=label, zorder=3)
    _draw_fit(ax, fit, [p[axis] for p in points])
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)


def _draw_fit(ax: Any, fit: dict[str, Any] | None, xs: Sequence[float]) -> None:
    if fit is None or not xs:
        return
    lo, hi = min(xs), max(xs)
    r2 = "n/a" if fit["r2"] is None else f"{fit['r2']:.2f}"
    ax.plot([lo, hi], [fit["slope"] * lo + fit["intercept"], fit["slope"] * hi +
                       fit["intercept"]], color="#303030", linestyle="--",
            label=f"slope {fit['slope']:.3g}/m, R$^2$ {r2}")
