"""Can the object be held at rest at one pose? A small, sound LP (issue #20).

At rest (zero velocity and acceleration, plan-format rule 5 with the object at rest
before step 0) the forces on the object must balance gravity and their torques about the
centre of mass must vanish. The forces allowed are those of plan-format rules 3-4:

- ``fingers.count`` fingers, each on some object facet, in the facet's Coulomb cone
  (``friction.finger``), of norm at most ``fingers.max_force`` (N);
- an environment force at each environment contact of the pose, in its Coulomb cone
  (``friction.environment``), of unbounded normal force.

The LP relaxes this so that it contains every true solution (so that an infeasible LP is
a proof, never a guess):

- any facet may take fingers (even one flush with a wall);
- a finger force at any point of a facet is a convex combination of the same force applied
  at the facet's two ends, so each facet gets two cone forces, one at each end;
- the finger norms are bounded through their normal components: a cone force ``f`` on a
  facet with unit normal ``n`` has ``n . f <= |f| <= max_force``, so the normal components
  of all finger forces sum to at most ``count * max_force`` (plus a relative margin of
  1e-3, against the LP's tolerances);
- the environment contacts are those the contact optimisation sees (within
  ``contact_tolerance``, never less than the format's 1e-4 m), plus, where an object vertex
  touches an environment corner, the cones about the normals of the object's two facets
  and of the environment's two edges there (a normal between two of them gives a cone
  inside the cone of theirs, so every normal rule 4 allows at a vertex-vertex contact is
  covered).

Frames: world frame, metres, newtons; torques (N m) about the centre of mass. In the
traversal plane gravity is out of the plane (table friction is not needed to stay still),
so every pose is held at rest by zero forces.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pyomo.environ as pyo
from shapely.geometry import LinearRing, LineString, Polygon
from shapely.geometry.base import BaseGeometry

from vimiqp.contact.environment import detect_contacts, environment_edges, protruding_corners
from vimiqp.contact.kinematics import body_points_world
from vimiqp.options import PlannerOptions
from vimiqp.scenario import Scenario
from vimiqp.solver import SolverSession

MARGIN = 1e-3  # relative slack on the finger bound: a proof must survive LP tolerances
FORMAT_TOUCH = 1e-4  # m: plan-format rule 4, an environment force within this of both outlines


@dataclass(frozen=True)
class Wrench:
    """A cone of forces applied at one world point: its generating rays (N per unit)."""

    point: tuple[float, float]
    rays: tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class Holding:
    """The verdict at one pose: ``held`` False only if the LP proved it infeasible.
    ``status`` is the LP's solver status; ``contacts`` the environment contacts used."""

    held: bool
    status: str
    contacts: int


def finger_wrenches(scenario: Scenario, pose: np.ndarray,
                    workspace: tuple[tuple[float, float], ...] | None = None,
                    margin: float = 0.0, within: BaseGeometry | None = None) -> list[Wrench]:
    """Each facet's finger cone, once at each end of the facet (world frame); with a
    ``workspace`` polygon (issue #15), at the ends of each piece of the facet inside it.
    ``margin`` (a fraction of each facet, the contact model's ``facet_margin``) trims both
    ends of every facet first: the contact model keeps its fingers that far inside.
    ``within`` (world frame), if given, cuts the facets further to where a finger can be."""
    mu = scenario.friction.finger
    world = body_points_world(np.asarray(scenario.object.vertices, dtype=float),
                              pose[None, :])[0]
    reach = None if workspace is None else Polygon(workspace)
    if within is not None:
        reach = within if reach is None else reach.intersection(within)
    out = []
    for k in range(len(world)):
        start, end = world[k], world[(k + 1) % len(world)]
        rays = _cone(_inward(start, end), mu)
        a, b = start + margin * (end - start), end - margin * (end - start)
        for end_a, end_b in _reachable_pieces(a, b, reach):
            out += [Wrench(end_a, rays), Wrench(end_b, rays)]
    return out


def _reachable_pieces(a: np.ndarray, b: np.ndarray, reach: BaseGeometry | None
                      ) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """The pieces (end points) of segment a-b inside ``reach`` (all of it without one)."""
    if reach is None:
        return [(tuple(a), tuple(b))]
    inside = reach.intersection(LineString([a, b]))
    lines = [g for g in getattr(inside, "geoms", [inside]) if g.geom_type == "LineString"]
    points = [g for g in getattr(inside, "geoms", [inside]) if g.geom_type == "Point"]
    out = [(tuple(g.coords[0]), tuple(g.coords[-1])) for g in lines if not g.is_empty]
    return out + [(tuple(g.coords[0]), tuple(g.coords[0])) for g in points]


def reaching_fingers(scenario: Scenario, pose: tuple[float, float, float]) -> list[int]:
    """The fingers whose workspace (issue #15) meets the object's outline at ``pose``; all
    of them without workspaces."""
    workspaces = scenario.fingers.limits.workspaces
    if workspaces is None:
        return list(range(scenario.fingers.count))
    p = np.asarray(pose, dtype=float)
    outline = LinearRing(body_points_world(np.asarray(scenario.object.vertices, dtype=float),
                                           p[None, :])[0])
    return [c for c, w in enumerate(workspaces) if Polygon(w).intersects(outline)]


def environment_wrenches(scenario: Scenario, pose: np.ndarray,
                         options: PlannerOptions) -> list[Wrench]:
    """The environment contacts at ``pose`` at rest (full cones), made generous at
    vertex-on-corner contacts (the object's facet normals there as well)."""
    tolerance = max(options.contact_tolerance, FORMAT_TOUCH)
    found = detect_contacts(scenario, pose[None, :], options.dt, tolerance, options.slip_speed)
    out = [Wrench(c.point, c.rays) for c in found]
    return out + _vertex_corner_wrenches(scenario, pose, tolerance)


def _vertex_corner_wrenches(scenario: Scenario, pose: np.ndarray,
                            tolerance: float) -> list[Wrench]:
    mu = scenario.friction.environment
    world = body_points_world(np.asarray(scenario.object.vertices, dtype=float),
                              pose[None, :])[0]
    n = len(world)
    out = []
    for corner in protruding_corners(scenario):
        for v in range(n):
            if np.linalg.norm(world[v] - corner) > tolerance:
                continue
            normals = [_inward(world[v - 1], world[v]), _inward(world[v], world[(v + 1) % n])]
            normals += [nrm for a, b, nrm in environment_edges(scenario)
                        if min(np.linalg.norm(a - corner), np.linalg.norm(b - corner)) < 1e-12]
            out += [Wrench(tuple(world[v]), _cone(nrm, mu)) for nrm in normals]
    return out


def _inward(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The unit inward normal of the CCW object facet a -> b."""
    t = (b - a) / np.linalg.norm(b - a)
    return np.array([-t[1], t[0]])


def _cone(normal: np.ndarray, mu: float) -> tuple[tuple[float, float], ...]:
    """The two edge rays of the Coulomb cone about ``normal``, n +- mu t (unit normal part)."""
    tangent = np.array([normal[1], -normal[0]])
    return (tuple(normal + mu * tangent), tuple(normal - mu * tangent))


def holding_at_rest(scenario: Scenario, pose: tuple[float, float, float],
                    options: PlannerOptions, time_limit: float = 10.0,
                    with_workspaces: bool = True) -> Holding:
    """Solve the holding LP at ``pose`` (x, y, theta; m, rad, world frame). With
    ``fingers.workspace`` set (and ``with_workspaces``), each finger pushes only where its
    workspace meets the facets, with its own norm bound."""
    p = np.asarray(pose, dtype=float)
    workspaces = scenario.fingers.limits.workspaces if with_workspaces else None
    f = scenario.fingers
    if workspaces is None:
        groups = [(finger_wrenches(scenario, p), f.count * f.max_force)]
    else:
        groups = [(finger_wrenches(scenario, p, w), f.max_force) for w in workspaces]
    env = environment_wrenches(scenario, p, options)
    model = _holding_model(scenario, p, groups, env)
    outcome = SolverSession(model, options.solver, options.mip_node_limit).solve(time_limit)
    return Holding(held=outcome.status != "infeasible", status=outcome.status,
                   contacts=len(env))


def _holding_model(scenario: Scenario, pose: np.ndarray,
                   groups: list[tuple[list[Wrench], float]],
                   env: list[Wrench]) -> pyo.ConcreteModel:
    """Force and torque balance at rest over cone weights (all >= 0); each group of finger
    wrenches shares one bound (N) on its normal components."""
    shape = scenario.object
    com = body_points_world(np.asarray([shape.com], dtype=float), pose[None, :])[0, 0]
    fingers = [w for group, _ in groups for w in group]
    wrenches = fingers + env
    m = pyo.ConcreteModel()
    index = [(w, r) for w, wrench in enumerate(wrenches) for r in range(len(wrench.rays))]
    m.lam = pyo.Var(index, domain=pyo.NonNegativeReals)
    weight = tuple(-shape.mass * g for g in scenario.gravity)  # forces must supply -m g

    def component(k: int) -> pyo.Expression:
        return sum(m.lam[w, r] * wrenches[w].rays[r][k] for w, r in index)

    m.force_x = pyo.Constraint(expr=component(0) == weight[0])
    m.force_y = pyo.Constraint(expr=component(1) == weight[1])
    m.torque = pyo.Constraint(expr=sum(
        m.lam[w, r] * _cross(np.subtract(wrenches[w].point, com), wrenches[w].rays[r])
        for w, r in index) == 0)
    m.finger_bound = pyo.ConstraintList()
    first = 0
    for group, bound in groups:
        weights = [m.lam[w, r] for w, r in index if first <= w < first + len(group)]
        if weights:
            m.finger_bound.add(sum(weights) <= bound * (1 + MARGIN))
        first += len(group)
    m.objective = pyo.Objective(expr=0.0)
    return m


def _cross(a: np.ndarray, b: tuple[float, float]) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def weight(scenario: Scenario) -> float:
    """The object's in-plane weight (N): m |g|."""
    return scenario.object.mass * math.hypot(*scenario.gravity)
