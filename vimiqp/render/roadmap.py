"""Picture of the roadmap: one panel per C-free slice (paper Fig. 4), best region path lit.

Each panel shows body-origin positions (metres, world frame, equal aspect) at one
orientation: C-free filled, its convex regions outlined, the regions of the best region
path filled and their centres joined, and the start and goal positions in their slices.
matplotlib on an Agg canvas only; never a window.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import PathPatch
from matplotlib.path import Path as MplPath
from shapely.geometry import Polygon

from vimiqp.fileio import atomic_path
from vimiqp.geometry.regions import polygons_of
from vimiqp.render.style import new_figure
from vimiqp.roadmap import Roadmap, RoadmapValues, Slice, best_region_path
from vimiqp.scenario import Scenario

FREE_FILL = "#dbe8f5"
REGION_EDGE = "#5b7fa6"
PATH_FILL = "#f6c667"
PATH_LINE = "#c0392b"
START = "#1b9e3a"
GOAL = "#7b2cbf"
PANEL_INCHES = 3.2


def render_roadmap(scenario: Scenario, roadmap: Roadmap, values: RoadmapValues,
                   dpi: float = 110) -> Figure:
    """The roadmap as a Figure (not saved): a grid with one panel per slice."""
    n = len(roadmap.slices)
    cols = min(n, math.ceil(math.sqrt(n)) + 1)
    rows = math.ceil(n / cols)
    bounds = _bounds(roadmap)
    aspect = (bounds[3] - bounds[1]) / (bounds[2] - bounds[0])
    panel_h = PANEL_INCHES * float(np.clip(aspect, 0.3, 1.5)) + 0.7  # + title and labels
    fig = new_figure(PANEL_INCHES * cols, panel_h * rows + 0.5, dpi)
    path = best_region_path(roadmap, values)
    for k, s in enumerate(roadmap.slices):
        ax = fig.add_subplot(rows, cols, k + 1)
        _draw_slice(ax, scenario, roadmap, s, path)
        ax.set_xlim(bounds[0], bounds[2])
        ax.set_ylim(bounds[1], bounds[3])
    fig.suptitle(_title(scenario, roadmap, values, path), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    return fig


def draw_roadmap(scenario: Scenario, roadmap: Roadmap, values: RoadmapValues,
                 path: Path) -> Path:
    """Write the roadmap picture as a PNG at ``path`` and return the path."""
    fig = render_roadmap(scenario, roadmap, values)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    return path


def _draw_slice(ax: Axes, scenario: Scenario, roadmap: Roadmap, s: Slice,
                path: tuple[int, ...]) -> None:
    for polygon in polygons_of(s.free):
        _fill(ax, polygon, FREE_FILL, "none")
    on_path = [i for i in path if roadmap.regions[i].slice_index == s.index]
    for i in s.regions:
        colour = PATH_FILL if i in on_path else "none"
        _fill(ax, roadmap.regions[i].polygon, colour, REGION_EDGE, width=0.6)
    _draw_path(ax, roadmap, path, s.index)
    for pose, colour, label in ((scenario.start, START, "start"), (scenario.goal, GOAL, "goal")):
        if pose.theta == s.theta:
            ax.plot(pose.x, pose.y, marker="o", color=colour, markersize=6, zorder=5)
            ax.annotate(label, (pose.x, pose.y), textcoords="offset points", xytext=(4, 4),
                        fontsize=7, color=colour)
    ax.set_title(f"{math.degrees(s.theta):.4g} deg ({len(s.regions)} regions)", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)", fontsize=7)
    ax.set_ylabel("y (m)", fontsize=7)
    ax.tick_params(labelsize=6)


def _draw_path(ax: Axes, roadmap: Roadmap, path: tuple[int, ...], slice_index: int) -> None:
    """Join consecutive path centres; a step to or from another slice is dashed."""
    for a, b in zip(path, path[1:], strict=False):
        ra, rb = roadmap.regions[a], roadmap.regions[b]
        if slice_index not in (ra.slice_index, rb.slice_index):
            continue
        xs, ys = zip(ra.centre, rb.centre, strict=True)
        style = "-" if ra.slice_index == rb.slice_index else "--"
        ax.plot(xs, ys, style, color=PATH_LINE, linewidth=1.2, zorder=4)
    for i in path:
        if roadmap.regions[i].slice_index == slice_index:
            ax.plot(*roadmap.regions[i].centre, ".", color=PATH_LINE, zorder=4)


def _fill(ax: Axes, polygon: Polygon, face: str, edge: str, width: float = 0.0) -> None:
    """A polygon with holes as one patch (even-odd rule via separate closed rings)."""
    rings = [np.asarray(polygon.exterior.coords)] + [np.asarray(r.coords)
                                                     for r in polygon.interiors]
    vertices = np.concatenate(rings)
    codes = np.concatenate([[MplPath.MOVETO] + [MplPath.LINETO] * (len(r) - 2)
                            + [MplPath.CLOSEPOLY] for r in rings])
    ax.add_patch(PathPatch(MplPath(vertices, codes), facecolor=face, edgecolor=edge,
                           linewidth=width))


def _bounds(roadmap: Roadmap) -> tuple[float, float, float, float]:
    boxes = np.array([s.free.bounds for s in roadmap.slices if not s.free.is_empty])
    if len(boxes) == 0:
        return (-1.0, -1.0, 1.0, 1.0)
    lo, hi = boxes[:, :2].min(axis=0), boxes[:, 2:].max(axis=0)
    pad = 0.05 * float(np.max(hi - lo))
    return (lo[0] - pad, lo[1] - pad, hi[0] + pad, hi[1] + pad)


def _title(scenario: Scenario, roadmap: Roadmap, values: RoadmapValues,
           path: tuple[int, ...]) -> str:
    head = (f"{scenario.name}: {len(roadmap.slices)} slices, {len(roadmap.regions)} regions, "
            f"{len(roadmap.edges)} edges")
    if not values.reachable:
        return head + " - goal unreachable"
    value = float(values.node_value[roadmap.start_region])
    return head + f"; best region path {len(path)} regions, {value:.3f} m"
