"""The plot of ``vimiqp batch --plot``: success rate and median time against each swept key.

One column per swept key (``vimiqp.runs.summary.Group``s): the share of runs solved and
verified above, the median planning time of those runs (s) below. Numeric values are drawn
at their value, others (scenario names, lists) in the sweep's order.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from vimiqp.fileio import atomic_path
from vimiqp.render.style import new_figure
from vimiqp.runs.summary import Group

SUCCESS_COLOUR = "#1f5fd6"
TIME_COLOUR = "#1b9e3a"
MAX_TICK = 18  # characters of a categorical tick label
MAX_INT_TICKS = 20  # whole-number values (seeds) get a tick each up to this many


def draw_summary(groups: Sequence[Group], keys: Sequence[str], path: Path,
                 dpi: float = 110) -> Path:
    """Write the PNG: per key, success rate (top) and median time (bottom) per value."""
    fig = new_figure(max(3.6 * len(keys), 4.0), 6.0, dpi)
    for k, key in enumerate(keys):
        mine = [g for g in groups if g.key == key]
        xs, ticks = _positions([g.value for g in mine])
        if ticks is None:  # numbers: left to right, whatever order they were given in
            order = sorted(range(len(xs)), key=xs.__getitem__)
            xs, mine = [xs[i] for i in order], [mine[i] for i in order]
        top = fig.add_subplot(2, len(keys), k + 1)
        top.plot(xs, [g.success_rate for g in mine], "o-", color=SUCCESS_COLOUR)
        top.set_ylim(-0.05, 1.05)
        top.set_ylabel("success rate")
        top.set_title(key, fontsize=9)
        bottom = fig.add_subplot(2, len(keys), len(keys) + k + 1, sharex=top)
        timed = [(x, g.median_time_s) for x, g in zip(xs, mine, strict=True)
                 if g.median_time_s is not None]
        bottom.plot([x for x, _ in timed], [t for _, t in timed], "s-", color=TIME_COLOUR)
        bottom.set_ylabel("median time, solved (s)")
        bottom.set_xlabel(key)
        bottom.set_ylim(0, 1.15 * max((t for _, t in timed), default=1.0) or 1.0)
        top.tick_params(labelbottom=False)
        if ticks is not None:
            bottom.set_xticks(range(len(ticks)), ticks, rotation=30, fontsize=7)
        elif all(isinstance(g.value, int) for g in mine) and len(mine) <= MAX_INT_TICKS:
            bottom.set_xticks(xs)  # seeds, counts: whole numbers only
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
    fig.suptitle("vimiqp batch: success rate and median time per swept key", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    with atomic_path(path) as tmp:
        fig.savefig(tmp)
    return path


def _positions(values: list[Any]) -> tuple[list[float], list[str] | None]:
    """x positions of the values: the numbers themselves, or 0, 1, ... with tick labels."""
    if values and all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return [float(v) for v in values], None
    labels = [v if isinstance(v, str) else json.dumps(v, separators=(",", ":"))
              for v in values]
    return [float(i) for i in range(len(values))], [_cut(label) for label in labels]


def _cut(text: str) -> str:
    return text if len(text) <= MAX_TICK else text[:MAX_TICK - 3] + "..."
