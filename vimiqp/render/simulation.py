"""The simulation animation (``simulation.gif``): the simulated object over the planned one.

Each frame shows the plan as ``plan.gif`` does (the planned object filled, its fingers and
planned forces) and, drawn over it in blue, the object where MuJoCo has it, the finger
spheres' centres and the simulated finger forces on the object. Simulated poses and
finger positions are interpolated linearly between knots; simulated forces are those of
the nearest knot (their mean over its window). Units: metres, newtons, seconds; world
frame. Drawn with matplotlib (Agg) like the plan's pictures: no OpenGL.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.patches import Polygon

from vimiqp.planfile import Plan
from vimiqp.render import style
from vimiqp.render.animation import write_frames
from vimiqp.simulate.result import Simulation

log = logging.getLogger(__name__)

SIMULATED = "#1f5fd6"  # the simulated object, fingers and forces
SIMULATED_FILL = "#8fb3f0"


def simulated_state(simulation: Simulation, t: float) -> tuple[np.ndarray, np.ndarray, int]:
    """The simulated pose (x, y, theta), finger centres (fingers x 2, m) at time ``t`` (s),
    interpolated between knots, and the index of the nearest knot."""
    knots = simulation.knots
    times = np.array([k.t for k in knots])
    i = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, max(len(knots) - 2, 0)))
    a = knots[i]
    b = knots[min(i + 1, len(knots) - 1)]
    alpha = float(np.clip((t - a.t) / max(b.t - a.t, 1e-12), 0.0, 1.0)) if b is not a else 0.0
    pose = np.add(a.simulated_pose, alpha * np.subtract(b.simulated_pose, a.simulated_pose))
    fa = np.array([f.simulated_position for f in a.fingers]).reshape(-1, 2)
    fb = np.array([f.simulated_position for f in b.fingers]).reshape(-1, 2)
    return pose, fa + alpha * (fb - fa), i if alpha < 0.5 else min(i + 1, len(knots) - 1)


def _draw_simulated(ax: Axes, plan: Plan, simulation: Simulation, t: float,
                    scale: float) -> tuple[list[Artist], str]:
    pose, fingers, nearest = simulated_state(simulation, t)
    knot = simulation.knots[nearest]
    artists: list[Artist] = []
    patch = Polygon(style.object_world(plan, tuple(pose)), closed=True, zorder=6.5, linewidth=1.4,
                    edgecolor=SIMULATED, facecolor=SIMULATED_FILL, alpha=0.55)
    ax.add_patch(patch)
    artists.append(patch)
    for c, f in enumerate(knot.fingers):
        (dot,) = ax.plot(*fingers[c], "o", markersize=3.5, color=SIMULATED, zorder=7.5)
        artists.append(dot)
        arrow = style.draw_arrow(ax, fingers[c], f.simulated_force, scale, SIMULATED, zorder=7.5)
        if arrow is not None:
            artists.append(arrow)
    verdict = "ends within tolerance" if simulation.passed else "misses the goal"
    label = (f"simulated (blue, {verdict}): step {knot.step}, tracking error "
             f"{100 * knot.tracking_error:.1f} cm")
    return artists, label


def draw_simulation(plan: Plan, simulation: Simulation, path: Path, fps: int = 15,
                    max_frames: int = 150) -> Path:
    """Write the animated GIF to ``path`` atomically; frames as ``plan.gif``'s."""
    path = Path(path)

    def overlay(ax: Any, t: float, scale: float) -> tuple[list[Any], str]:
        return _draw_simulated(ax, plan, simulation, t, scale)

    times = write_frames(plan, path, fps, max_frames, overlay)
    log.info("simulation animation: %s (%d frames)", path, len(times))
    return path
