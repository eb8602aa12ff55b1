"""What each finger is told to do, and when (pure numpy, no MuJoCo).

**When the plan's forces act.** The balance of plan-format rule 5 at knot k uses
``(c[k] - 2 c[k-1] + c[k-2]) / dt^2``: the *central* second difference at knot k-1. Read
as a continuous motion, the plan's velocity ``(c[k] - c[k-1]) / dt`` is the velocity at the
middle of the interval (t[k-1], t[k]), and the forces of knot k take the object from the
middle of one interval to the middle of the next. So the forces of knot k act over the
*window* (t[k-1] - dt/2, t[k] - dt/2]. Held constant over that window, they bring the
object exactly onto the planned pose at every knot whenever the plan's acceleration is
constant over two steps (in general within dt^2 |a[k+1] - a[k]| / 8). Held over
(t[k-1], t[k]] instead, the object lags its plan by half a step of its velocity (dt v / 2,
5 cm at 1 m/s). The plan's object is at rest before step 0, held by knot 0's forces, so
the simulation starts at t[0] - 3 dt/2 with the object at rest at the first pose and
knot 0's window (which also lets the soft contacts settle). The last window is held
until t[N-1], the last knot, where the final error is measured.

**Window k** (knot k's forces and contacts) gives each finger:

- **feed-forward**: the planned force of knot k (N, world frame), the force the finger
  applies on the object; pushed through the finger sphere (gravity compensated, small
  inertia) the contact passes it on;
- **contact**: the sphere collides with the object only when the finger is in contact at
  knot k (a planned facet). A finger with no facet is a point that touches nothing; that
  also keeps a finger moving between facets from cutting through a corner of the object;
- **position target** (the sphere's centre, m, world frame): a finger in contact at knot
  k rides on the planned motion of the object: its body-frame contact point at knot k,
  pushed out by the sphere's radius along the facet's outward normal, carried by the
  plan's pose interpolated linearly in (x, y, theta) between knots (the sticking contact
  of rule 3; a straight line between the knots' world points would cut a chord through a
  turning object). A free finger moves on the straight line from its planned position at
  knot k-1 to the one at knot k over the window. Target velocities are the exact
  derivatives of these paths. In a contact's normal direction the position feedback
  only presses in: a sphere deeper than its target is the soft contact's own
  penetration, and reading it as an error would take kp x depth off the planned squeeze;
- **onset**: when a finger starts a contact (no facet at knot k-1, a facet at k), its
  sphere is placed at its target at the window's start, with the target's velocity. The
  plan gives no path for the approach, and a free finger touches nothing, so where it
  was before has no effect on the object.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from vimiqp.errors import PlanFileError
from vimiqp.planfile import Plan

__all__ = ["FingerLeg", "PlannedPath", "Window", "finger_schedule", "outward_normals"]


@dataclass(frozen=True)
class FingerLeg:
    """One finger over one window. ``force`` is the feed-forward (N, world frame);
    ``body_point`` the sphere centre in the body frame (m) when in contact, else None and
    the centre moves from ``start`` to ``end`` (m, world frame) over the window."""

    contact: bool
    onset: bool
    force: tuple[float, float]
    body_point: tuple[float, float] | None
    start: tuple[float, float]
    end: tuple[float, float]
    body_normal: tuple[float, float] = (0.0, 0.0)  # the facet's outward normal, in contact


class PlannedPath:
    """The plan's motion in continuous time: poses (x, y, theta; m, rad) at any time (s).

    It is the motion that the plan's own accelerations produce when held over their
    windows (the module doc): at rest at the first pose until t[0] - 3 dt/2, then on
    window k the constant acceleration a[k] = (q[k] - 2 q[k-1] + q[k-2]) / dt^2 of rule 5
    (a[0] = 0; the last window keeps a[N-1] until t[N-1]). It has the plan's velocity
    (q[k] - q[k-1]) / dt at the middle of each interval and passes within
    dt^2 |a[k+1]| / 8 of knot k. Fingers in contact ride on this motion, so that a grasp
    that holds the object moves with it and need not slip."""

    def __init__(self, plan: Plan) -> None:
        q = np.array([s.pose for s in plan.steps], dtype=float)
        dt = plan.dt
        v = np.vstack([np.zeros((1, 3)), np.diff(q, axis=0) / dt])  # v[k] at t[k] - dt/2
        a = np.vstack([np.zeros((1, 3)), np.diff(v, axis=0) / dt])  # a[k] over window k
        self.dt = dt
        self.t0 = plan.steps[0].t - 1.5 * dt  # start of window 0
        self.accel = a
        self.velocity = np.vstack([np.zeros((1, 3)), v[:-1]])  # at the start of window k
        starts = [q[0]]
        for k in range(1, len(q)):
            starts.append(starts[-1] + self.velocity[k - 1] * dt + a[k - 1] * dt * dt / 2)
        self.starts = np.array(starts)  # position at the start of window k

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """The pose and its velocity (m/s, rad/s) at time ``t``."""
        k = int(min(max((t - self.t0) // self.dt, 0), len(self.starts) - 1))
        tau = max(t - (self.t0 + k * self.dt), 0.0)
        a, v0 = self.accel[k], self.velocity[k]
        return self.starts[k] + v0 * tau + a * tau * tau / 2, v0 + a * tau


@dataclass(frozen=True)
class Window:
    """Knot ``knot``'s forces and contacts, over the simulated times (t_start, t_end] (s)."""

    knot: int
    t_start: float
    t_end: float
    legs: tuple[FingerLeg, ...]

    def targets(self, path: PlannedPath, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Sphere centres (fingers x 2, m) and their velocities (m/s) at time ``t``."""
        pos, vel, _ = self.commands(path, t)
        return pos, vel

    def commands(self, path: PlannedPath,
                 t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Sphere centres (fingers x 2, m), their velocities (m/s) and, for fingers in
        contact, their facets' inward unit normals (world frame; zero when free) at time
        ``t``."""
        q, dq = path.at(t)
        c, s = np.cos(q[2]), np.sin(q[2])
        span = max(self.t_end - self.t_start, 1e-12)
        a = min(max((t - self.t_start) / span, 0.0), 1.0)
        pos = np.empty((len(self.legs), 2))
        vel = np.empty((len(self.legs), 2))
        inward = np.zeros((len(self.legs), 2))
        for i, leg in enumerate(self.legs):
            if leg.body_point is not None:
                bx, by = leg.body_point
                rx, ry = c * bx - s * by, s * bx + c * by
                pos[i] = (q[0] + rx, q[1] + ry)
                vel[i] = (dq[0] - dq[2] * ry, dq[1] + dq[2] * rx)
                nx, ny = leg.body_normal
                inward[i] = (-(c * nx - s * ny), -(s * nx + c * ny))
            else:
                start, end = np.asarray(leg.start), np.asarray(leg.end)
                pos[i] = start + a * (end - start)
                vel[i] = (end - start) / span
        return pos, vel, inward


def outward_normals(vertices: Sequence[Sequence[float]]) -> np.ndarray:
    """Unit outward normals (body frame) of a CCW polygon's facets; facet k runs from
    vertex k to vertex k+1."""
    v = np.asarray(vertices, dtype=float)
    edge = np.roll(v, -1, axis=0) - v
    n = np.column_stack([edge[:, 1], -edge[:, 0]])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def finger_schedule(plan: Plan, radius: float) -> tuple[Window, ...]:
    """Windows 0..N-1 of the plan (see the module doc); ``radius`` is the sphere's (m).
    Window k spans (t[k-1] - dt/2, t[k] - dt/2] with t[-1] = t[0] - dt (the object at rest
    before step 0, held by knot 0's forces), and the last one reaches t[N-1].

    Raises PlanFileError when a step has another number of fingers than step 0 or a facet
    that the object does not have (a plan the format's reader accepts but that cannot be
    driven)."""
    steps = plan.steps
    count = len(steps[0].fingers) if steps else 0
    normals = outward_normals(plan.object.vertices)
    for i, step in enumerate(steps):
        if len(step.fingers) != count:
            raise PlanFileError(f"steps[{i}].fingers: expected {count} fingers, as at step 0 "
                                f"(got {len(step.fingers)})")
        for c, f in enumerate(step.fingers):
            if f.facet is not None and not 0 <= f.facet < len(normals):
                raise PlanFileError(f"steps[{i}].fingers[{c}].facet: expected a facet from 0 "
                                    f"to {len(normals) - 1} (got {f.facet})")
    centres = [[_centre(step.pose, f.position, f.facet, normals, radius) for f in step.fingers]
               for step in steps]
    half = plan.dt / 2
    out = []
    for k in range(len(steps)):
        legs = []
        for c, f in enumerate(steps[k].fingers):
            before = steps[max(k - 1, 0)].fingers[c]
            body = None if f.facet is None else _to_body(steps[k].pose, centres[k][c])
            normal = (0.0, 0.0) if f.facet is None else \
                (float(normals[f.facet][0]), float(normals[f.facet][1]))
            legs.append(FingerLeg(contact=f.facet is not None,
                                  onset=f.facet is not None and before.facet is None,
                                  force=(float(f.force[0]), float(f.force[1])),
                                  body_point=body, start=centres[max(k - 1, 0)][c],
                                  end=centres[k][c], body_normal=normal))
        t_start = (steps[k - 1].t if k else steps[0].t - plan.dt) - half
        t_end = steps[k].t - half if k < len(steps) - 1 else steps[-1].t
        out.append(Window(k, t_start, t_end, tuple(legs)))
    return tuple(out)


def _centre(pose: Sequence[float], position: Sequence[float], facet: int | None,
            normals: np.ndarray, radius: float) -> tuple[float, float]:
    """The sphere centre (m, world frame) of a finger: its planned point, pushed out by
    ``radius`` along its facet's outward normal when it is in contact."""
    if facet is None:
        return (float(position[0]), float(position[1]))
    c, s = np.cos(pose[2]), np.sin(pose[2])
    nx, ny = normals[facet]
    wx, wy = c * nx - s * ny, s * nx + c * ny
    return (float(position[0] + radius * wx), float(position[1] + radius * wy))


def _to_body(pose: Sequence[float], point: Sequence[float]) -> tuple[float, float]:
    c, s = np.cos(pose[2]), np.sin(pose[2])
    dx, dy = point[0] - pose[0], point[1] - pose[1]
    return (float(c * dx + s * dy), float(-s * dx + c * dy))
