"""The growing object-contact trajectory of the forward search, and its conversion
to a plan file. Poses are (x, y, theta) in metres and radians, world frame."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vimiqp.contact import ContactSolution, CtoProblem, FingerBoundary
from vimiqp.geometry.polygons import to_world
from vimiqp.planfile import ContactForce, FingerState, Plan, PlanObject, PlanStats, Step
from vimiqp.scenario import Scenario


@dataclass
class StepContacts:
    """Fingers and forces of one step, as solved."""

    fingers: tuple[FingerState, ...]
    s: tuple[float, ...]
    environment: tuple[ContactForce, ...]
    ground: tuple[ContactForce, ...]


@dataclass
class Trajectory:
    """Poses and solved contacts so far (mutable, owned by one search)."""

    poses: list[np.ndarray] = field(default_factory=list)
    contacts: list[StepContacts | None] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.poses)

    def truncate(self, length: int) -> None:
        del self.poses[length:]
        del self.contacts[length:]

    def extend(self, poses: np.ndarray) -> None:
        for p in poses:
            self.poses.append(np.asarray(p, dtype=float))
            self.contacts.append(None)

    def insert_rest(self, at: int, steps: int) -> None:
        """Put ``steps`` copies of step ``at - 1``'s pose in before step ``at``: the object
        rests there. The contacts from ``at`` on are dropped, since their velocities
        change."""
        self.poses[at:at] = [self.poses[at - 1].copy() for _ in range(steps)]
        self.contacts[at:] = [None] * (len(self.poses) - at)

    def remove(self, at: int, count: int) -> None:
        """Take out ``count`` steps from ``at`` (a rest ``insert_rest`` put in); the
        contacts from ``at`` on are dropped."""
        del self.poses[at:at + count]
        self.contacts[at:] = [None] * (len(self.poses) - at)

    def array(self) -> np.ndarray:
        return np.array(self.poses).reshape(-1, 3)

    def boundary(self, first_step: int) -> FingerBoundary | None:
        """Finger state before ``first_step`` for an incremental solve (None at 0)."""
        if first_step == 0:
            return None
        last = self.contacts[first_step - 1]
        before = self.contacts[first_step - 2] if first_step >= 2 else last
        assert last is not None and before is not None
        return FingerBoundary(
            positions=np.array([f.position for f in last.fingers]),
            positions_before=np.array([f.position for f in before.fingers]),
            facet=tuple(f.facet for f in last.fingers),
            s=last.s,
        )

    def grasp(self, step: int) -> tuple[int | None, ...]:
        """The facet each finger holds at ``step`` (None: off), as solved."""
        contacts = self.contacts[step]
        assert contacts is not None
        return tuple(f.facet for f in contacts.fingers)

    def store(self, problem: CtoProblem, sol: ContactSolution, offset: int) -> None:
        """Record a solution whose problem's step 0 is trajectory step ``offset``."""
        for i, t in enumerate(problem.steps):
            fingers = tuple(
                FingerState(tuple(sol.positions[c, i]), tuple(sol.forces[c, i]),
                            None if sol.facets[c, i] < 0 else int(sol.facets[c, i]))
                for c in range(problem.fingers))
            env = tuple(ContactForce(ec.point, tuple(sol.env_forces[e]), ec.normal)
                        for e, ec in enumerate(problem.env_contacts)
                        if ec.step == t and np.linalg.norm(sol.env_forces[e]) > 1e-9)
            # Every support point is listed, a sticking one with no force too: the table
            # always touches, and `verify` needs them all to tell a slide (plan-format).
            ground = tuple(ContactForce(gc.point, tuple(sol.ground_forces[g]))
                           for g, gc in enumerate(problem.ground) if gc.step == t)
            self.contacts[offset + t] = StepContacts(fingers, tuple(sol.s[:, i]), env, ground)


def plan_from_trajectory(scenario: Scenario, trajectory: Trajectory | None, status: str,
                         message: str, stats: PlanStats, node_path: tuple[int, ...]) -> Plan:
    """The plan file of a search outcome (steps only when solved)."""
    shape = scenario.object
    steps: tuple[Step, ...] = ()
    if trajectory is not None and status == "solved":
        dt = scenario.planner.dt
        steps = tuple(
            Step(t=round(i * dt, 9), pose=(float(p[0]), float(p[1]), float(p[2])),
                 fingers=c.fingers, environment_forces=c.environment, ground_forces=c.ground)
            for i, (p, c) in enumerate(zip(trajectory.poses, trajectory.contacts, strict=True))
            if c is not None)
    return Plan(
        scenario=scenario.name, status=status, plane=scenario.plane,  # type: ignore[arg-type]
        dt=scenario.planner.dt, gravity=scenario.gravity,
        object=PlanObject(shape.vertices, shape.com, shape.mass, shape.inertia),
        boundary=scenario.environment.boundary, obstacles=scenario.environment.obstacles,
        friction_finger=scenario.friction.finger,
        friction_environment=scenario.friction.environment,
        friction_ground=scenario.friction.ground if scenario.plane == "traversal" else None,
        start=scenario.start.as_tuple(), goal=scenario.goal.as_tuple(), steps=steps,
        message=message, stats=stats, node_path=node_path,
    )


def trajectory_from_plan(plan: Plan) -> Trajectory:
    """A solved plan's poses and contacts as the search's trajectory: the inverse of
    ``plan_from_trajectory`` (each touching finger's contact point s recovered from its
    position on its facet, ``plan_contact_points``)."""
    trajectory = Trajectory()
    trajectory.extend(np.array([step.pose for step in plan.steps]))
    for i, (step, s) in enumerate(zip(plan.steps, plan_contact_points(plan), strict=True)):
        trajectory.contacts[i] = StepContacts(step.fingers, tuple(float(v) for v in s),
                                              step.environment_forces, step.ground_forces)
    return trajectory


def plan_contact_points(plan: Plan) -> np.ndarray:
    """Steps x fingers: where each finger touches its facet, s in 0..1 from the facet's
    first vertex (the object's vertices, CCW, in the body frame, placed at the step's
    pose); 0 for a finger off contact."""
    body = np.asarray(plan.object.vertices, dtype=float)
    fingers = max((len(step.fingers) for step in plan.steps), default=0)
    s = np.zeros((len(plan.steps), fingers))
    for i, step in enumerate(plan.steps):
        world = to_world(body, step.pose)
        for c, finger in enumerate(step.fingers):
            if finger.facet is not None:
                a, b = world[finger.facet], world[(finger.facet + 1) % len(world)]
                s[i, c] = (np.asarray(finger.position) - a) @ (b - a) / ((b - a) @ (b - a))
    return s
