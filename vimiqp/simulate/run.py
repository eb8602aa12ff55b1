"""Execute a plan open-loop in MuJoCo, knot by knot (``simulate_plan``).

The object starts at rest at the plan's first pose, at t[0] - 3 dt/2. The run goes
through the plan's windows (schedule.py: window k holds knot k's forces and contacts and
lasts the plan's ``dt``), each cut into ``dt / timestep`` simulator steps; before each
step every finger's two motors get ``kp (target - x) + kd (target velocity - v) +
feed-forward``, the pair's norm cut to the force limit. At each knot's time the object's
pose is taken and compared with the planned pose; the forces on the object are averaged
over each window. Nothing here prints; MuJoCo is imported here only, inside the function.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from vimiqp.errors import PlanFileError, SimulationError
from vimiqp.geometry.collision import free_space
from vimiqp.planfile import Plan, Step
from vimiqp.scenario import Environment
from vimiqp.simulate.diagnose import diagnose
from vimiqp.simulate.model import FINGER_BIT, SceneModel, build_scene
from vimiqp.simulate.options import DEFAULT_MAX_FORCE, SimulationOptions
from vimiqp.simulate.result import FingerRecord, KnotRecord, Simulation
from vimiqp.simulate.schedule import PlannedPath, Window, finger_schedule

__all__ = ["simulate_plan"]

STEP_MULTIPLE_TOL = 1e-9  # relative: dt / timestep this close to a whole number is one
WORLD_TOL = 1e-3  # m: a centre of mass this far outside the free space has left the world


def simulate_plan(plan: Plan, options: SimulationOptions | None = None,
                  max_force: float = DEFAULT_MAX_FORCE,
                  max_force_source: str = "default") -> Simulation:
    """Run ``plan`` in MuJoCo with fingers limited to ``max_force`` N (see the module doc).

    Raises PlanFileError for a plan that cannot be simulated (no steps, changing finger
    count, unknown facet) and SimulationError when the options do not fit the plan or
    MuJoCo cannot build the model."""
    import mujoco  # a few tenths of a second to import: only when simulating

    options = options or SimulationOptions()
    started = time.perf_counter()
    if len(plan.steps) < 1:
        raise PlanFileError(f"{plan.scenario}: steps: no steps to simulate (status "
                            f"{plan.status})")
    if not (math.isfinite(max_force) and max_force > 0):
        raise SimulationError(f"fingers.max_force: expected a positive force (got {max_force})")
    windows = finger_schedule(plan, options.finger_radius)
    t0 = windows[0].t_start
    bounds = [_step_index(w.t_end - t0, options.timestep, plan.dt) for w in windows]
    knot_at = {_step_index(s.t - t0, options.timestep, plan.dt): k
               for k, s in enumerate(plan.steps)}
    scene = build_scene(plan, options, max_force)
    try:
        model = mujoco.MjModel.from_xml_string(scene.xml)
    except ValueError as exc:
        raise SimulationError(f"MuJoCo cannot build the model of {plan.scenario}: "
                              f"{' '.join(str(exc).split())}") from None
    sim = _Runner(plan, scene, model, options, max_force, mujoco)
    sim.start(windows[0], t0)
    sums: list[_Sums] = []
    snapshots: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    diverged = None
    done = 0
    for window, end in zip(windows, bounds, strict=True):
        total = sim.window(window, done, end, t0, knot_at, snapshots)
        done = end
        if total is None:
            diverged = window.knot
            break
        sums.append(total)
    knots = [sim.record(k, plan.steps[k], snapshots[k], sums[k],
                        bounds[k] - (bounds[k - 1] if k else 0))
             for k in range(len(plan.steps)) if k in snapshots and k < len(sums)]
    return _summarise(plan, options, knots, diverged, max_force, max_force_source,
                      time.perf_counter() - started, sim.steps)


def _step_index(elapsed: float, timestep: float, dt: float) -> int:
    """The simulator step at which ``elapsed`` seconds have passed; the plan's half step
    must be a whole number of timesteps."""
    half = dt / 2 / timestep
    if abs(half - round(half)) > STEP_MULTIPLE_TOL * half or round(half) < 1:
        raise SimulationError(f"simulation.timestep: expected a whole fraction of half the "
                              f"plan's dt {dt:g} s (got {timestep:g} s)")
    return int(round(elapsed / timestep))


@dataclass
class _Sums:
    """Forces on the object summed over an interval's simulator steps (N)."""

    fingers: np.ndarray
    touching: np.ndarray
    saturated: np.ndarray
    environment: np.ndarray
    ground: np.ndarray
    contacts: int


class _Runner:
    """The compiled model, its state and the index arrays the loop needs."""

    def __init__(self, plan: Plan, scene: SceneModel, model: Any, options: SimulationOptions,
                 max_force: float, mujoco: Any) -> None:
        mj = mujoco
        self.mj, self.plan, self.scene, self.m, self.options = mj, plan, scene, model, options
        self.d = mj.MjData(model)
        self.max_force = max_force
        self.steps = 0
        m = model
        self.axes = scene.plane.axes
        joint = m.joint
        self.obj_q = [int(joint(n).qposadr[0]) for n in ("object_x", "object_y", "object_theta")]
        self.obj_v = [int(joint(n).dofadr[0]) for n in ("object_x", "object_y", "object_theta")]
        f = scene.fingers
        self.fq = np.array([[int(joint(f"finger{c}_{a}").qposadr[0]) for a in "xy"]
                            for c in range(f)], dtype=int).reshape(f, 2)
        self.fv = np.array([[int(joint(f"finger{c}_{a}").dofadr[0]) for a in "xy"]
                            for c in range(f)], dtype=int).reshape(f, 2)
        geom = m.geom
        self.finger_geoms = [int(geom(f"finger{c}").id) for c in range(f)]
        ngeom = int(m.ngeom)
        # kind of each geom: -1 object, 0 world, 1 table, 2 + c finger c
        self.kind = np.zeros(ngeom, dtype=int)
        for name in scene.object_geoms:
            self.kind[int(geom(name).id)] = -1
        if scene.table:
            self.kind[int(geom(scene.table).id)] = 1
        for c, g in enumerate(self.finger_geoms):
            self.kind[g] = 2 + c
        self.vertices = np.asarray(plan.object.vertices, dtype=float)
        self.com = np.asarray(plan.object.com, dtype=float)
        self.path = PlannedPath(plan)

    # --- state -------------------------------------------------------------------------
    def pose(self) -> np.ndarray:
        return np.array([self.d.qpos[i] for i in self.obj_q])

    def finger_positions(self) -> np.ndarray:
        return np.asarray(self.d.qpos)[self.fq]

    def start(self, first: Window, t0: float) -> None:
        """The object at rest at the first pose, each finger at its first target, at t0."""
        q = self.d.qpos
        for i, value in zip(self.obj_q, self.plan.steps[0].pose, strict=True):
            q[i] = value
        if self.scene.fingers:
            q[self.fq], _ = first.targets(self.path, t0)
        self.d.time = t0
        self.mj.mj_forward(self.m, self.d)

    def window(self, window: Window, done: int, end: int, t0: float, knot_at: dict[int, int],
               snapshots: dict[int, tuple[np.ndarray, np.ndarray]]) -> _Sums | None:
        """Run simulator steps ``done`` .. ``end`` under ``window``; the summed forces on
        the object, or None when the state stopped being finite. Poses at knots go to
        ``snapshots``."""
        m, d, mj, opt = self.m, self.d, self.mj, self.options
        n = self.scene.fingers
        h = opt.timestep
        for c, leg in enumerate(window.legs):
            m.geom_contype[self.finger_geoms[c]] = FINGER_BIT if leg.contact else 0
        pos0, vel0 = window.targets(self.path, t0 + done * h)
        for c, leg in enumerate(window.legs):
            if leg.onset:  # a new contact starts at its target (schedule.py, "onset")
                d.qpos[self.fq[c]] = pos0[c]
                d.qvel[self.fv[c]] = vel0[c]
        ff = np.array([leg.force for leg in window.legs], dtype=float).reshape(n, 2)
        sums = _Sums(np.zeros((n, 2)), np.zeros(n), np.zeros(n), np.zeros(2), np.zeros(2), 0)
        qpos, qvel, ctrl = d.qpos, d.qvel, d.ctrl
        for i in range(done, end):
            if n:
                target, speed, inward = window.commands(self.path, t0 + i * h)
                error = target - qpos[self.fq]
                deeper = np.minimum(np.einsum("ij,ij->i", error, inward), 0.0)
                error -= deeper[:, None] * inward  # press in, never pull out (schedule.py)
                u = opt.kp * error + opt.kd * (speed - qvel[self.fv]) + ff
                norm = np.hypot(u[:, 0], u[:, 1])
                cut = norm > self.max_force
                u[cut] *= (self.max_force / norm[cut])[:, None]
                sums.saturated += cut
                ctrl[:] = u.reshape(-1)
            mj.mj_step(m, d)
            self.steps += 1
            self._add_contacts(sums)
            if i + 1 in knot_at:
                if not np.all(np.isfinite(qpos)):
                    return None
                snapshots[knot_at[i + 1]] = (self.pose(), self.finger_positions())
        if not np.all(np.isfinite(qpos)):
            return None
        return sums

    def _add_contacts(self, sums: _Sums) -> None:
        """Add every contact's force on the object (world frame, plan plane) to ``sums``."""
        d = self.d
        ncon = int(d.ncon)
        if ncon == 0:
            return
        con = d.contact
        g1, g2 = np.asarray(con.geom1[:ncon]), np.asarray(con.geom2[:ncon])
        adr = np.asarray(con.efc_address[:ncon])
        frame = np.asarray(con.frame[:ncon]).reshape(ncon, 3, 3)
        live = adr >= 0
        local = np.zeros((ncon, 3))
        efc = np.asarray(d.efc_force)
        local[live, 0] = efc[adr[live]]  # elliptic cones: normal, then the two tangents
        local[live, 1] = efc[adr[live] + 1]
        local[live, 2] = efc[adr[live] + 2]
        world = np.einsum("nij,ni->nj", frame, local)  # force on geom2 (normal: 1 -> 2)
        k1, k2 = self.kind[g1], self.kind[g2]
        on_object = np.where((k2 == -1)[:, None], world, -world)
        other = np.where(k2 == -1, k1, k2)
        ax, ay, _ = self.axes
        planar = on_object[:, [ax, ay]]
        env = other == 0
        sums.environment += planar[env].sum(axis=0)
        sums.contacts = max(sums.contacts, int(np.count_nonzero(env & (local[:, 0] > 0))))
        sums.ground += planar[other == 1].sum(axis=0)
        for c in range(self.scene.fingers):
            mine = other == 2 + c
            if np.any(mine):
                sums.fingers[c] += planar[mine].sum(axis=0)
                sums.touching[c] += 1

    # --- records -----------------------------------------------------------------------
    def record(self, k: int, step: Step, snapshot: tuple[np.ndarray, np.ndarray],
               sums: _Sums, substeps: int) -> KnotRecord:
        """The figures of knot ``k``: its pose, and the forces of its window (``sums``,
        over ``substeps`` simulator steps)."""
        pose, positions = snapshot
        planned = np.asarray(step.pose, dtype=float)
        rot_s, rot_p = _rotation(pose[2]), _rotation(planned[2])
        tracking = float(np.max(np.hypot(*((self.vertices @ rot_s.T + pose[:2])
                                           - (self.vertices @ rot_p.T + planned[:2])).T)))
        com_err = float(np.hypot(*((rot_s @ self.com + pose[:2]) - (rot_p @ self.com
                                                                     + planned[:2]))))
        angle = math.degrees(abs(math.remainder(pose[2] - planned[2], 2 * math.pi)))
        n = max(substeps, 1)
        fingers = tuple(FingerRecord(
            planned_force=_pair(f.force), simulated_force=_pair(sums.fingers[c] / n),
            planned_position=_pair(f.position), simulated_position=_pair(positions[c]),
            planned_contact=f.facet is not None, touching=float(sums.touching[c]) / n,
            saturated=float(sums.saturated[c]) / n) for c, f in enumerate(step.fingers))
        return KnotRecord(
            step=k, t=float(step.t), planned_pose=_triple(planned), simulated_pose=_triple(pose),
            position_error=com_err, angle_error_deg=angle, tracking_error=tracking,
            fingers=fingers,
            planned_environment=_sum(c.force for c in step.environment_forces),
            simulated_environment=_pair(sums.environment / n),
            environment_contacts=sums.contacts,
            planned_ground=_sum(c.force for c in step.ground_forces),
            simulated_ground=_pair(sums.ground / n))


def _summarise(plan: Plan, options: SimulationOptions, knots: list[KnotRecord],
               diverged: int | None, max_force: float, source: str, wall: float,
               steps: int) -> Simulation:
    tracking = [k.tracking_error for k in knots]
    worst = int(np.argmax(tracking))
    first = next((k.step for k in knots if k.tracking_error > options.track_threshold), None)
    dropped = None
    if plan.plane == "sagittal":
        com = np.asarray(plan.object.com)
        for k in knots:
            ys = _rotation(k.simulated_pose[2]) @ com + k.simulated_pose[:2]
            yp = _rotation(k.planned_pose[2]) @ com + k.planned_pose[:2]
            if yp[1] - ys[1] > options.drop_distance:
                dropped = k.step
                break
    free = free_space(Environment(boundary=plan.boundary, obstacles=plan.obstacles))
    left = None
    com = np.asarray(plan.object.com)
    for k in knots:
        c = _rotation(k.simulated_pose[2]) @ com + k.simulated_pose[:2]
        if not shapely.dwithin(free, shapely.points(c[0], c[1]), WORLD_TOL):
            left = k.step
            break
    last = knots[-1]
    complete = diverged is None and last.step == len(plan.steps) - 1
    pos_err = last.position_error if complete else math.inf
    ang_err = last.angle_error_deg if complete else math.inf
    passed = complete and pos_err <= options.position_tolerance \
        and ang_err <= options.angle_tolerance_deg
    duration = plan.steps[-1].t - plan.steps[0].t
    return Simulation(
        scenario=plan.scenario, plane=plan.plane, passed=bool(passed),
        final_position_error=pos_err, final_angle_error_deg=ang_err,
        worst_tracking_error=float(tracking[worst]), worst_tracking_step=knots[worst].step,
        first_divergence_step=first, dropped_step=dropped, left_world_step=left,
        diverged_step=diverged, max_force=max_force, max_force_source=source,
        plan_duration_s=float(duration), wall_time_s=wall, simulator_steps=steps,
        options=options, knots=tuple(knots),
        diagnosis=diagnose(plan, knots, options.track_threshold,
                           options.finger_friction_scale))


def _rotation(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def _pair(v: object) -> tuple[float, float]:
    a = np.asarray(v, dtype=float)
    return (float(a[0]), float(a[1]))


def _triple(v: object) -> tuple[float, float, float]:
    a = np.asarray(v, dtype=float)
    return (float(a[0]), float(a[1]), float(a[2]))


def _sum(forces: Iterable[tuple[float, float]]) -> tuple[float, float]:
    total = np.zeros(2)
    for f in forces:
        total += np.asarray(f, dtype=float)
    return _pair(total)
