"""Why a simulated plan diverged: the plan's own figures around the first divergence.

``diagnose`` looks at the knots from where the tracking error last was small (a quarter
of ``track_threshold``) up to the first knot beyond it, and names the first cause that
the plan or the simulation shows there, in this order:

1. **unbalanced step**: the plan's own balance (plan-format rule 5, recomputed here with
   exact cross products) is off by more than ``BALANCE_FORCE`` (force, x m g) or
   ``BALANCE_TORQUE`` (torque, x m g r, r the largest com-to-vertex distance);
2. **unplanned contact**: the world pushes on the simulated object (more than
   ``CONTACT_FORCE`` x m g) at a step where the plan has no environment force: the plan
   runs into the world;
3. **no friction margin**: a contact the plan keeps sticking (every finger in contact; an
   environment contact whose body point moves slower than 1 mm/s) asks for at least
   ``NO_MARGIN`` of its friction cone, |f_t| >= 0.99 mu f_n. A rigid Coulomb contact can
   hold there; a soft one creeps, and any error in the other forces makes it slip;
4. **missing support**: the plan's environment pushes with more than ``CONTACT_FORCE`` x
   m g where the simulated object touches nothing of the world;
5. **force limit**: a finger's command was cut to ``fingers.max_force``;
6. **contact lost**: a finger the plan keeps in contact touched the object in less than
   half of its window's simulator steps (it slid off its facet, or the object moved away);
7. otherwise a **soft-contact effect**: the plan is balanced, has margin and is
   executable, and the difference is MuJoCo's soft, slightly penetrating contacts and the
   continuous execution of discrete steps.

Only the first cause found is named, with its step and figures; it is a pointer for a
person, not a proof. Units: N, m, N m; cone use is |f_t| / (mu f_n).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from vimiqp.constants import GRAVITY
from vimiqp.planfile import Plan
from vimiqp.simulate.result import KnotRecord
from vimiqp.simulate.schedule import outward_normals

__all__ = ["balance_residuals", "diagnose", "sticking_cone_use"]

BALANCE_FORCE = 0.005  # x m g: half of what verify accepts (0.01)
BALANCE_TORQUE = 0.01  # x m g r: a fifth of what verify accepts (0.05)
NO_MARGIN = 0.99  # share of the friction cone a sticking contact may use with margin
STILL_SPEED = 1e-3  # m/s: an environment contact point slower than this sticks
MIN_NORMAL = 1e-3  # N: contacts pressing less than this are ignored
LOST_CONTACT = 0.5  # share of a window's steps a planned contact must touch
CONTACT_FORCE = 0.05  # x m g: an environment force this large is a contact


def balance_residuals(plan: Plan, k: int) -> tuple[float, float]:
    """The plan's own force and torque residual at step ``k`` (rule 5), as shares of
    m g and m g r."""
    steps, o = plan.steps, plan.object
    com = np.asarray(o.com, dtype=float)

    def centre(i: int) -> np.ndarray:
        p = steps[max(i, 0)].pose
        return _rot(p[2]) @ com + np.asarray(p[:2])

    def angle(i: int) -> float:
        return steps[max(i, 0)].pose[2]

    acc = (centre(k) - 2 * centre(k - 1) + centre(k - 2)) / plan.dt ** 2
    alpha = (angle(k) - 2 * angle(k - 1) + angle(k - 2)) / plan.dt ** 2
    step = steps[k]
    total = o.mass * np.asarray(plan.gravity, dtype=float)
    torque = 0.0
    c = centre(k)
    forces = [(f.position, f.force) for f in step.fingers] \
        + [(e.point, e.force) for e in step.environment_forces] \
        + [(g.point, g.force) for g in step.ground_forces]
    for point, force in forces:
        total = total + np.asarray(force)
        torque += (point[0] - c[0]) * force[1] - (point[1] - c[1]) * force[0]
    radius = float(np.max(np.hypot(*(np.asarray(o.vertices) - com).T)))
    weight = o.mass * GRAVITY
    return (float(np.hypot(*(o.mass * acc - total))) / weight,
            abs(o.inertia * alpha - torque) / (weight * radius))


def sticking_cone_use(plan: Plan, k: int, finger_scale: float = 1.0) -> list[tuple[float, str]]:
    """(|f_t| / (mu f_n), which contact) for every contact the plan keeps sticking at
    step ``k`` and that presses with at least 1 mN; fingers' mu is the plan's times
    ``finger_scale`` (the simulation's)."""
    step = plan.steps[k]
    pose = step.pose
    normals = outward_normals(plan.object.vertices) @ _rot(pose[2]).T
    out = []
    for c, f in enumerate(step.fingers):
        if f.facet is None or not 0 <= f.facet < len(normals):
            continue
        inward = -normals[f.facet]
        out += _cone(f.force, inward, finger_scale * plan.friction_finger, f"finger {c + 1}")
    before = plan.steps[max(k - 1, 0)].pose
    for j, e in enumerate(step.environment_forces):
        if e.normal is None:
            continue
        body = _rot(pose[2]).T @ (np.asarray(e.point) - pose[:2])
        earlier = _rot(before[2]) @ body + np.asarray(before[:2])
        if float(np.hypot(*(np.asarray(e.point) - earlier))) / plan.dt <= STILL_SPEED:
            out += _cone(e.force, np.asarray(e.normal), plan.friction_environment,
                         f"environment contact {j + 1} at ({e.point[0]:.3f}, {e.point[1]:.3f})")
    return out


def _cone(force: Sequence[float], normal: np.ndarray, mu: float,
          name: str) -> list[tuple[float, str]]:
    f = np.asarray(force, dtype=float)
    fn = float(f @ normal)
    if fn < MIN_NORMAL or mu <= 0:
        return []
    ft = abs(float(f[0] * normal[1] - f[1] * normal[0]))
    return [(ft / (mu * fn), name)]


def diagnose(plan: Plan, knots: Sequence[KnotRecord], threshold: float,
             finger_scale: float = 1.0) -> str:
    """One line: where the simulation first left the plan by ``threshold`` m and the first
    cause found around it (see the module doc); "" when it never did. ``finger_scale``:
    the simulation's ``finger_friction_scale``."""
    first = next((i for i, k in enumerate(knots) if k.tracking_error > threshold), None)
    if first is None:
        return ""
    onset = first
    while onset > 0 and knots[onset - 1].tracking_error > threshold / 4:
        onset -= 1
    onset = max(onset - 1, 0)
    # knot k's pose is taken in the middle of window k + 1 (schedule.py), so that window
    # belongs to the divergence too
    span = range(knots[onset].step, min(knots[first].step + 2, len(plan.steps)))
    head = (f"diverges at step {knots[first].step} (tracking error "
            f"{100 * knots[first].tracking_error:.1f} cm; small until step {span[0]}): ")
    for k in span:
        force, torque = balance_residuals(plan, k)
        if force > BALANCE_FORCE or torque > BALANCE_TORQUE:
            return head + (f"unbalanced step in the plan: step {k}'s force residual "
                           f"{force:.3f} m g, torque residual {torque:.3f} m g r")
    by_step = {k.step: k for k in knots}
    weight = plan.object.mass * GRAVITY
    for k in span:
        record = by_step.get(k)
        planned = float(np.hypot(*record.planned_environment)) if record else 0.0
        if record and planned == 0 and \
                float(np.hypot(*record.simulated_environment)) > CONTACT_FORCE * weight:
            return head + (f"unplanned contact: at step {k} the world pushes on the object "
                           f"with {np.hypot(*record.simulated_environment):.2f} N where the "
                           "plan has no environment force (the plan runs into the world)")
    edge = [(k, use, name) for k in span
            for use, name in sticking_cone_use(plan, k, finger_scale)
            if use >= NO_MARGIN]
    if edge:  # the one nearest the divergence, the most used of its step
        last = max(k for k, _, _ in edge)
        worst = max(((use, name, k) for k, use, name in edge if k == last))
        steps = sorted({k for k, _, _ in edge})
        return head + (f"no friction margin: {worst[1]} uses {100 * worst[0]:.0f}% of its "
                       f"friction cone at step {worst[2]} (sticking contacts at the cone's "
                       f"edge at steps {_ranges(steps)})")
    for k in span:
        record = by_step.get(k)
        if record is None:
            continue
        if np.hypot(*record.planned_environment) > CONTACT_FORCE * weight \
                and record.environment_contacts == 0:
            return head + (f"missing support: at step {k} the plan's environment pushes with "
                           f"{np.hypot(*record.planned_environment):.2f} N, but the simulated "
                           "object touches nothing of the world")
    for k in span:
        record = by_step.get(k)
        if record is None:
            continue
        for c, f in enumerate(record.fingers):
            if f.planned_contact and f.saturated > 0:
                return head + (f"force limit: finger {c + 1}'s command was cut to the limit in "
                               f"{100 * f.saturated:.0f}% of step {k}'s window")
            if f.planned_contact and f.touching < LOST_CONTACT:
                return head + (f"contact lost: finger {c + 1} touched the object in "
                               f"{100 * f.touching:.0f}% of step {k}'s window")
    return head + ("soft-contact effect: the plan is balanced and keeps friction margin "
                   "there; the difference is MuJoCo's soft contacts and the continuous "
                   "execution of discrete steps")


def _ranges(values: Sequence[int]) -> str:
    """[1, 2, 3, 5] -> "1-3, 5"."""
    out: list[str] = []
    for v in values:
        if out and int(out[-1].split("-")[-1]) == v - 1:
            out[-1] = f"{out[-1].split('-')[0]}-{v}"
        else:
            out.append(str(v))
    return ", ".join(out) or "-"


def _rot(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])
