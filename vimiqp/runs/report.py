"""The Markdown report of ``vimiqp bench``: timing against the paper, ablations and the
complexity fits, as plain strings (the Fig. 9 plot is ``vimiqp.render.complexity``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from vimiqp.runs.bench import BenchResult, ScenarioSummary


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
