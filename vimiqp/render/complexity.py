"""The complexity plot of ``vimiqp bench``, in the style of the paper's Fig. 9: each counter
against the goal's SE(2) distance from the start (m), with its fitted line and slope; a
second row against the goal's distance along the path it was taken from, when known.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from vimiqp.fileio import atomic_path
from vimiqp.render.style import new_figure
from vimiqp.runs.complexity import COUNTERS

COUNTER_LABELS = {"value_iterations": "value iterations $N_{VI}$",
                  "nodes_explored": "nodes explored $N_N$",
                  "cto_calls": "contact optimisations $N_{MIP}$",
                  "planning_time_s": "planning time (s)"}
SUCCESS_COLOUR = "#1f5fd6"
FAILURE_COLOUR = "#c0392b"


def draw_complexity(complexity: dict[str, Any], path: Path, dpi: float = 110) -> Path:
    """Write the Fig. 9 style plot (PNG): one panel per counter and one for the time,
    against the distance from the start; a second row against the distance along the path
    when the results have it."""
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
    with atomic_path(path) as tmp:
        fig.savefig(tmp)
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
