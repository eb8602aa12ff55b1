"""The data of one contact-trajectory optimisation (CTO, paper Sec. IV-C).

Everything that the sampled object trajectory fixes is computed here, before any
model is built: kinematics, facet geometry at every step, environment contacts and
their cones, and the finger's free-space pieces. The model builders only read it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from shapely.geometry import MultiPoint, Polygon

from vimiqp.constants import GRAVITY
from vimiqp.contact.environment import EnvContact, GroundContact, detect_contacts, ground_contacts
from vimiqp.contact.freespace import (
    HalfPlanes,
    halfplanes_of,
    object_pieces,
    workspace_box,
    world_pieces,
)
from vimiqp.contact.kinematics import body_points_world, object_kinematics
from vimiqp.finger_limits import FingerLimits
from vimiqp.geometry.polygons import rotation
from vimiqp.geometry.regions import convex_pieces
from vimiqp.options import PlannerOptions
from vimiqp.scenario import Scenario

EDGE_SEPARATION = 1e-6  # of s: a break nearer an edge than this adds no piece


@dataclass(frozen=True)
class FingerBoundary:
    """Fingers at the two steps before the optimised window (incremental solves).

    ``positions`` (C x 2, m) at step t0-1, ``positions_before`` at t0-2; ``facet`` and
    ``s`` (position along the facet, 0..1) of each finger at t0-1, None if not in contact.
    """

    positions: np.ndarray
    positions_before: np.ndarray
    facet: tuple[int | None, ...]
    s: tuple[float, ...]


@dataclass(frozen=True)
class KnownContacts:
    """Exact contacts of every optimised step, e.g. the plan the search stitched from its
    windows: the facet each finger holds, ``facets[finger][step - first_step]`` (None:
    off), and its contact point ``s`` there (0..1 along the facet; 0 when off)."""

    facets: tuple[tuple[int | None, ...], ...]
    s: tuple[tuple[float, ...], ...]


@dataclass(frozen=True)
class CtoProblem:
    """One CTO instance: trajectory data plus which steps are optimised."""

    poses: np.ndarray  # T x 3 (x, y, theta), world frame
    first_step: int  # steps first_step..T-1 are optimised
    dt: float
    mass: float
    inertia: float
    gravity: np.ndarray  # (2,), m/s^2
    mu_finger: float
    fingers: int
    max_normal_force: float  # N, so that |force| <= max_force inside the cone
    com: np.ndarray  # T x 2
    acceleration: np.ndarray  # T x 2
    angular_acceleration: np.ndarray  # T
    facet_a: np.ndarray  # T x F x 2, world start point of each facet
    facet_b: np.ndarray  # T x F x 2
    facet_normal: np.ndarray  # T x F x 2, unit, into the object
    facet_tangent: np.ndarray  # T x F x 2, unit, from a to b
    facet_length: np.ndarray  # F
    env_contacts: tuple[EnvContact, ...]
    ground: tuple[GroundContact, ...]
    world_pieces: tuple[HalfPlanes, ...]
    object_pieces: tuple[HalfPlanes, ...]  # body frame
    bounds: tuple[float, float, float, float]  # finger positions: xmin, ymin, xmax, ymax
    boundary: FingerBoundary | None
    with_cost: bool
    options: PlannerOptions
    # (finger, t): the moves t -> t+1 whose straight path is kept out of the turning object
    # at inner points (added by solve_cto where a solution without them cut through it)
    swept_moves: frozenset[tuple[int, int]] = frozenset()
    # the robot's limits on the fingers (issue #15) and each finger's workspace as convex
    # pieces (world frame; empty without workspaces)
    limits: FingerLimits = field(default_factory=FingerLimits)
    workspace_pieces: tuple[tuple[HalfPlanes, ...], ...] = ()
    # exact contacts known beforehand (a plan's own), from which a cost call starts
    # (the whole plan's cost, issue #16)
    start: KnownContacts | None = None
    # contact points s (0..1 along a facet) where the envelope's pieces are cut besides
    # its mccormick_segments equal ones, for every finger and step: added by solve_cto
    # where the envelope's torques were not exact and the polish found none
    envelope_breaks: tuple[float, ...] = ()
    # grasps (each finger's facet, None: off) that the last optimised step may not hold: the
    # arrivals a backtracked search gave up on (search/reentry.py, "Arrival regrasps")
    forbidden_grasps: tuple[tuple[int | None, ...], ...] = ()

    @property
    def steps(self) -> range:
        return range(self.first_step, len(self.poses))

    @property
    def facets(self) -> range:
        return range(len(self.facet_length))

    @property
    def torque_scale(self) -> float:
        """m g R (N m), R the largest distance from the com to a vertex: the unit of the
        torque tolerance (``vimiqp.search.exactness.torque_scale``, from the poses)."""
        t = self.first_step
        radius = float(np.max(np.linalg.norm(self.facet_a[t] - self.com[t], axis=1)))
        return self.mass * GRAVITY * radius

    @property
    def envelope_edges(self) -> tuple[float, ...]:
        """The envelope's piece edges along s: ``mccormick_segments`` equal pieces between
        the facet margins, cut again at ``envelope_breaks`` (ascending Python floats)."""
        lo, hi = self.options.facet_margin, 1.0 - self.options.facet_margin
        edges = np.linspace(lo, hi, self.options.mccormick_segments + 1).tolist()
        for cut in sorted(self.envelope_breaks):
            if lo < cut < hi and min(abs(cut - e) for e in edges) > EDGE_SEPARATION:
                edges.append(float(cut))
        return tuple(sorted(edges))

    @property
    def widest_margin(self) -> float:
        """The largest robustness margin beta of one finger (N, Fig. 6): the distance to
        the cone's edge of the full normal force with no tangential part,
        mu f_n,max / sqrt(1 + mu^2)."""
        mu = self.mu_finger
        return 1.0 / math.sqrt(1 + mu * mu) * mu * self.max_normal_force

    def object_piece_at(self, piece: int, t: int) -> HalfPlanes:
        """Object piece ``piece`` in the world frame at step t."""
        hp = self.object_pieces[piece]
        x, y, theta = self.poses[t]
        A = hp.A @ rotation(theta).T  # noqa: N806
        return HalfPlanes(A, hp.b + A @ np.array([x, y]))


def build_problem(scenario: Scenario, poses: np.ndarray, options: PlannerOptions,
                  first_step: int = 0, boundary: FingerBoundary | None = None,
                  with_cost: bool = False) -> CtoProblem:
    """Assemble the CTO data for ``poses`` (T x 3) of ``scenario``."""
    poses = np.asarray(poses, dtype=float)
    shape = scenario.object
    body = np.asarray(shape.vertices, dtype=float)
    kin = object_kinematics(poses, shape.com, options.dt)
    world = body_points_world(body, poses)
    a, b = world, np.roll(world, -1, axis=1)
    length = np.linalg.norm(b - a, axis=2)
    tangent = (b - a) / length[..., None]
    normal = np.stack([-tangent[..., 1], tangent[..., 0]], axis=-1)
    ws = workspace_box(scenario, poses, options.finger_reach)
    if boundary is not None:
        # the fingers must be able to start where the previous solve left them
        pts = np.vstack([boundary.positions, boundary.positions_before])
        ws = ws.union(MultiPoint(pts).buffer(0.01)).envelope
    mu = scenario.friction.finger
    return CtoProblem(
        poses=poses, first_step=first_step, dt=options.dt, mass=shape.mass,
        inertia=shape.inertia, gravity=np.asarray(scenario.gravity, dtype=float),
        mu_finger=mu, fingers=scenario.fingers.count,
        max_normal_force=scenario.fingers.max_force / math.sqrt(1 + mu * mu),
        com=kin.com, acceleration=kin.acceleration,
        angular_acceleration=kin.angular_acceleration,
        facet_a=a, facet_b=b, facet_normal=normal, facet_tangent=tangent,
        facet_length=length[0],
        env_contacts=detect_contacts(scenario, poses, options.dt, options.contact_tolerance,
                                     options.slip_speed),
        ground=ground_contacts(scenario, poses, options.dt, options.slip_speed),
        world_pieces=world_pieces(scenario, ws, options.finger_radius),
        object_pieces=object_pieces(shape.vertices),
        bounds=tuple(float(v) for v in ws.bounds),  # type: ignore[arg-type]
        boundary=boundary, with_cost=with_cost, options=options,
        limits=scenario.fingers.limits,
        workspace_pieces=workspace_pieces(scenario.fingers.limits),
    )


def workspace_pieces(limits: FingerLimits) -> tuple[tuple[HalfPlanes, ...], ...]:
    """Each finger's workspace polygon as convex pieces, in half-plane form (world, m)."""
    if limits.workspaces is None:
        return ()
    return tuple(tuple(halfplanes_of(piece) for piece in convex_pieces(Polygon(polygon)))
                 for polygon in limits.workspaces)
