"""The scenario types (`vimiqp.scenario/1`, see docs/scenario-format.md) as frozen dataclasses.

A leaf of the import graph: reading and checking files is `vimiqp.scenario.reader`.

Angles are degrees in the file and radians in every dataclass. Lengths metres,
masses kilograms, forces newtons. Polygons are stored counter-clockwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from vimiqp.constants import GRAVITY
from vimiqp.finger_limits import FingerLimits
from vimiqp.geometry.polygons import (
    Point,
    centroid,
    inertia_about_centroid,
    radius_of_gyration,
)
from vimiqp.options import PlannerOptions

FORMAT = "vimiqp.scenario/1"
Plane = Literal["sagittal", "traversal"]


@dataclass(frozen=True)
class Pose:
    """Pose of the body origin in the world frame: metres and radians."""

    x: float
    y: float
    theta: float

    def as_tuple(self) -> tuple[float, float, float]:
        return (self.x, self.y, self.theta)

    def text(self) -> str:
        """The pose for a message: ``(x m, y m, theta deg)``, plain numbers."""
        return f"({self.x:.6g} m, {self.y:.6g} m, {math.degrees(self.theta):.4g} deg)"


@dataclass(frozen=True)
class ObjectShape:
    """The manipulated rigid body: outline in the body frame (CCW) and mass (kg)."""

    vertices: tuple[Point, ...]
    mass: float = 0.1

    @property
    def com(self) -> Point:
        """Centre of mass in the body frame (the polygon's centroid, uniform density)."""
        return centroid(self.vertices)

    @property
    def inertia(self) -> float:
        """Moment of inertia about the centre of mass (kg m^2)."""
        return inertia_about_centroid(self.vertices, self.mass)

    @property
    def radius_of_gyration(self) -> float:
        """sqrt(I / m) in metres."""
        return radius_of_gyration(self.vertices)

    @property
    def radius(self) -> float:
        """Largest distance from the centre of mass to a vertex (m)."""
        cx, cy = self.com
        return max(math.hypot(x - cx, y - cy) for x, y in self.vertices)


@dataclass(frozen=True)
class Environment:
    """The world: free space is the interior of ``boundary`` minus the ``obstacles``."""

    boundary: tuple[Point, ...]
    obstacles: tuple[tuple[Point, ...], ...] = ()


@dataclass(frozen=True)
class Friction:
    """Coulomb coefficients (dimensionless), and how the table carries the object in the
    traversal plane: ``area`` (a uniform plate, the default) or ``vertices`` (the paper's
    equal loads at the vertices)."""

    finger: float = 0.1
    environment: float = 0.1
    ground: float = 0.3
    ground_support: str = "area"


@dataclass(frozen=True)
class Fingers:
    """Point fingers: how many, the bound on each force's norm (N), and the robot's
    kinematic limits on them (none by default)."""

    count: int = 2
    max_force: float = 10.0
    limits: FingerLimits = field(default_factory=FingerLimits)


@dataclass(frozen=True)
class Scenario:
    """One planning problem, as read from a scenario file."""

    name: str
    plane: Plane
    object: ObjectShape
    environment: Environment
    start: Pose
    goal: Pose
    friction: Friction = field(default_factory=Friction)
    fingers: Fingers = field(default_factory=Fingers)
    planner: PlannerOptions = field(default_factory=PlannerOptions)
    description: str = ""
    source: str = "<memory>"

    @property
    def gravity(self) -> tuple[float, float]:
        """In-plane gravity (m/s^2): along -y in the sagittal plane, none in the traversal."""
        return (0.0, -GRAVITY) if self.plane == "sagittal" else (0.0, 0.0)
