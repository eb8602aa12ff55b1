"""The MuJoCo model of a plan, as MJCF text built from the plan file alone.

Frames. The plan's plane is embedded in MuJoCo's 3-D world (metres, radians):

- sagittal: plan (x, y) -> MuJoCo (x, z), gravity along -z, the out-of-plane axis is
  MuJoCo's y. The object's angle theta (counter-clockwise in the plan's x-y) is a hinge
  about MuJoCo's -y axis, so that the hinge's angle *is* theta. The object slides on x
  and z.
- traversal: plan (x, y) -> MuJoCo (x, y), the table's top is z = 0 and gravity is
  along -z; the angle is a hinge about +z. The object slides on x and y, and also on z,
  so that the table carries its weight: MuJoCo makes friction only from a normal force,
  and without that joint the table could press on nothing.

Bodies. The world is static: the solid part (a frame box around the boundary minus the
free space, obstacles included) cut into convex pieces by the planner's geometry
(``convex_pieces``), each extruded out of the plane as a convex mesh prism. The object
is one body whose geoms are its own convex pieces (extruded ``thickness``), with the
plan's mass, centre of mass and inertia (about the hinge axis; the other two axes
never turn). Each finger is a sphere of ``finger_radius`` on two slide joints in the
plane, gravity compensated, driven by one motor per joint whose force range is the
finger force limit. In the traversal plane each finger also has a passive vertical slide
on a weak spring (0.1 N/m): a finger fixed in height would carry part of the object's
weight by friction, and the table's normal force, and with it the ground friction,
would shrink.

Contacts. Geoms are filtered by bit masks: the world and the table touch the object;
fingers touch only the object (not the world, not each other: the plan's fingers are
points that keep clear of walls on their own). MuJoCo takes the larger friction of two
touching geoms, so the object's geoms have none and each contact gets the plan's
coefficient of the other side: ``friction.environment`` for the world, ``finger`` for
fingers, ``ground`` for the table. Every contact has ``condim`` 3 (Coulomb friction),
elliptic cones and the options' ``solref``, ``solimp`` and ``impratio``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Polygon, box

from vimiqp.constants import GRAVITY
from vimiqp.geometry.collision import free_space
from vimiqp.geometry.regions import convex_pieces
from vimiqp.planfile import Plan
from vimiqp.scenario import Environment
from vimiqp.simulate.options import SimulationOptions

__all__ = ["PlaneMap", "SceneModel", "build_scene", "world_pieces"]

WORLD_BIT, FINGER_BIT = 2, 4  # contype bits; the object's conaffinity has both
MIN_PIECE_WIDTH = 1e-6  # m: a world piece thinner than this (area / longest side) is dropped
TABLE_DEPTH = 0.05  # m: how far the traversal walls reach below the table's top (z = 0)
FINGER_Z_STIFFNESS = 0.1  # N/m: the traversal fingers' passive vertical spring


@dataclass(frozen=True)
class PlaneMap:
    """Where the plan's plane lies in MuJoCo's world: plan x and y and the out-of-plane
    direction as MuJoCo axis indices, and the hinge axis whose angle is the plan's theta."""

    plane: str

    @property
    def axes(self) -> tuple[int, int, int]:
        return (0, 2, 1) if self.plane == "sagittal" else (0, 1, 2)

    @property
    def hinge(self) -> tuple[float, float, float]:
        return (0.0, -1.0, 0.0) if self.plane == "sagittal" else (0.0, 0.0, 1.0)

    def point(self, xy: Sequence[float], out: float = 0.0) -> tuple[float, float, float]:
        """A plan point (m) at ``out`` metres off the plane, in MuJoCo's coordinates."""
        p = [0.0, 0.0, 0.0]
        ax, ay, ao = self.axes
        p[ax], p[ay], p[ao] = float(xy[0]), float(xy[1]), float(out)
        return (p[0], p[1], p[2])

    def planar(self, v: Sequence[float]) -> tuple[float, float]:
        """The plan-plane components of a MuJoCo vector (m or N)."""
        ax, ay, _ = self.axes
        return (float(v[ax]), float(v[ay]))


@dataclass(frozen=True)
class SceneModel:
    """The MJCF text and the names the simulation looks up in the compiled model.

    ``object_out`` is the out-of-plane coordinate (m) of the object's mid-plane, where the
    fingers act; ``world_geoms`` and ``object_geoms`` name the geoms; ``table`` is the
    traversal table's geom name ("" in the sagittal plane)."""

    xml: str
    plane: PlaneMap
    fingers: int
    object_geoms: tuple[str, ...]
    world_geoms: tuple[str, ...]
    table: str
    object_out: float


def world_pieces(plan: Plan, pad: float) -> tuple[np.ndarray, ...]:
    """The solid world as convex pieces (k x 2 vertex arrays, m, world frame, CCW): a box
    ``pad`` metres larger than the boundary on every side, minus the free space."""
    free = free_space(Environment(boundary=plan.boundary, obstacles=plan.obstacles))
    minx, miny, maxx, maxy = free.bounds
    frame = box(minx - pad, miny - pad, maxx + pad, maxy + pad)
    return tuple(np.asarray(p.exterior.coords)[:-1] for p in convex_pieces(frame.difference(free))
                 if p.area / _longest_side(p) > MIN_PIECE_WIDTH)


def _longest_side(p: Polygon) -> float:
    c = np.asarray(p.exterior.coords)
    return float(np.max(np.hypot(*np.diff(c, axis=0).T)))


def build_scene(plan: Plan, options: SimulationOptions, max_force: float) -> SceneModel:
    """The MJCF of ``plan`` (see the module doc) with fingers limited to ``max_force`` N."""
    pm = PlaneMap(plan.plane)
    h = options.thickness
    sagittal = plan.plane == "sagittal"
    obj_lo, obj_hi = (-h / 2, h / 2) if sagittal else (0.0, h)
    world_lo, world_hi = (-h, h) if sagittal else (-TABLE_DEPTH, 2 * h)
    size = _world_size(plan)
    mu_env = plan.friction_environment
    mu_finger = options.finger_friction_scale * plan.friction_finger
    assets: list[str] = []
    world: list[str] = []
    pieces = world_pieces(plan, pad=0.2 * size)
    for k, piece in enumerate(pieces):
        assets.append(_mesh(f"world{k}", piece, world_lo, world_hi, pm))
        world.append(f'<geom name="world{k}" type="mesh" mesh="world{k}" contype="{WORLD_BIT}" '
                     f'conaffinity="0" friction="{mu_env:.17g} 0 0"/>')
    table = ""
    if not sagittal:
        table = "table"
        b = np.asarray(plan.boundary, dtype=float)
        (x0, y0), (x1, y1) = b.min(axis=0) - size, b.max(axis=0) + size
        ground = plan.friction_ground or 0.0
        centre = ((x0 + x1) / 2, (y0 + y1) / 2, 0.0)
        world.append(f'<geom name="table" type="plane" pos="{_v(centre)}" '
                     f'size="{_v(((x1 - x0) / 2, (y1 - y0) / 2, 1.0))}" '
                     f'contype="{WORLD_BIT}" conaffinity="0" friction="{ground:.17g} 0 0"/>')
    parts = [np.asarray(p.exterior.coords)[:-1]
             for p in convex_pieces(Polygon(plan.object.vertices))]
    object_geoms = tuple(f"object{k}" for k in range(len(parts)))
    for name, part in zip(object_geoms, parts, strict=True):
        assets.append(_mesh(name, part, obj_lo, obj_hi, pm))
    body = _object_body(plan, pm, object_geoms, (obj_lo + obj_hi) / 2)
    mid = (obj_lo + obj_hi) / 2
    fingers = len(plan.steps[0].fingers) if plan.steps else 0
    finger_xml, motors = _fingers(fingers, pm, options, mu_finger, max_force, mid)
    sr = f"{options.solref_timeconst:.17g} {options.solref_dampratio:.17g}"
    si = " ".join(f"{v:.17g}" for v in options.solimp)
    # sagittal: the plan's own gravity; traversal: the weight presses on the table only
    gravity = pm.point(plan.gravity) if sagittal else (0.0, 0.0, -GRAVITY)
    xml = "\n".join([
        f'<mujoco model="vimiqp {_attr(plan.scenario)}">',
        '  <compiler angle="radian" inertiafromgeom="false"/>',
        f'  <option timestep="{options.timestep:.17g}" gravity="{_v(gravity)}" '
        f'integrator="implicitfast" cone="elliptic" impratio="{options.impratio:.17g}">',
        '    <flag multiccd="enable"/>',
        '  </option>',
        f'  <default><geom condim="3" solref="{sr}" solimp="{si}"/></default>',
        "  <asset>", *("    " + a for a in assets), "  </asset>",
        "  <worldbody>", *("    " + w for w in world), body, *finger_xml, "  </worldbody>",
        "  <actuator>", *("    " + a for a in motors), "  </actuator>",
        "</mujoco>",
    ])
    return SceneModel(xml=xml, plane=pm, fingers=fingers, object_geoms=object_geoms,
                      world_geoms=tuple(f"world{k}" for k in range(len(pieces))),
                      table=table, object_out=mid)


def _object_body(plan: Plan, pm: PlaneMap, geoms: tuple[str, ...], mid: float) -> str:
    """The object: slide joints along plan x and y (and MuJoCo z in traversal), the hinge,
    the plan's inertia about the hinge axis (the same on the two axes that never turn)."""
    o = plan.object
    ax_x = pm.point((1.0, 0.0))
    ax_y = pm.point((0.0, 1.0))
    joints = [f'<joint name="object_x" type="slide" axis="{_v(ax_x)}"/>',
              f'<joint name="object_y" type="slide" axis="{_v(ax_y)}"/>']
    if plan.plane != "sagittal":
        joints.append('<joint name="object_z" type="slide" axis="0 0 1"/>')
    joints.append(f'<joint name="object_theta" type="hinge" axis="{_v(pm.hinge)}"/>')
    lines = ['    <body name="object">', *("      " + j for j in joints),
             f'      <inertial pos="{_v(pm.point(o.com, mid))}" mass="{o.mass:.17g}" '
             f'diaginertia="{o.inertia:.17g} {o.inertia:.17g} {o.inertia:.17g}"/>']
    lines += [f'      <geom name="{g}" type="mesh" mesh="{g}" contype="0" '
              f'conaffinity="{WORLD_BIT | FINGER_BIT}" friction="0 0 0"/>' for g in geoms]
    lines.append("    </body>")
    return "\n".join(lines)


def _fingers(count: int, pm: PlaneMap, options: SimulationOptions, mu: float,
             max_force: float, mid: float) -> tuple[list[str], list[str]]:
    bodies, motors = [], []
    r, m = options.finger_radius, options.finger_mass
    inertia = 0.4 * m * r * r  # a solid sphere's; its rotations are not joints anyway
    for c in range(count):
        bodies += [
            f'    <body name="finger{c}" pos="{_v(pm.point((0.0, 0.0), mid))}" gravcomp="1">',
            f'      <joint name="finger{c}_x" type="slide" axis="{_v(pm.point((1.0, 0.0)))}"/>',
            f'      <joint name="finger{c}_y" type="slide" axis="{_v(pm.point((0.0, 1.0)))}"/>',
            *([f'      <joint name="finger{c}_z" type="slide" axis="0 0 1" '
               f'stiffness="{FINGER_Z_STIFFNESS:g}"/>'] if pm.plane != "sagittal" else []),
            f'      <inertial pos="0 0 0" mass="{m:.17g}" diaginertia="{_v((inertia,) * 3)}"/>',
            f'      <geom name="finger{c}" type="sphere" size="{r:.17g}" contype="{FINGER_BIT}" '
            f'conaffinity="0" friction="{mu:.17g} 0 0"/>',
            "    </body>"]
        for axis in ("x", "y"):
            motors.append(f'<motor name="finger{c}_{axis}" joint="finger{c}_{axis}" '
                          f'forcelimited="true" forcerange="{-max_force:.17g} {max_force:.17g}"/>')
    return bodies, motors


def _mesh(name: str, polygon: np.ndarray, lo: float, hi: float, pm: PlaneMap) -> str:
    """A convex polygon (m) extruded from ``lo`` to ``hi`` off the plane, as a mesh asset."""
    points = [pm.point(p, out) for out in (lo, hi) for p in polygon]
    return f'<mesh name="{name}" vertex="{" ".join(_v(p) for p in points)}"/>'


def _world_size(plan: Plan) -> float:
    b = np.asarray(plan.boundary, dtype=float)
    return float(np.max(np.ptp(b, axis=0)))


def _v(values: Sequence[float]) -> str:
    return " ".join(f"{float(v):.17g}" for v in values)


def _attr(text: str) -> str:
    """``text`` safe inside an XML attribute."""
    return "".join(c if c.isalnum() or c in "-_. " else "_" for c in text)[:80] or "plan"

