"""Which object motion each try of a roadmap edge proposes (paper Sec. IV-B, extended).

Tries come in pairs; the planner rests the object before the odd one so the fingers can
regrasp. By default an edge tries the straight line (tries 0-1), a pivot about a vertex
that touches the environment (2-3), then random motions through a sampled intermediate
pose. An edge that turns an object touching nothing (sagittal plane) first tries
supported pivots (0-3): turning it in the air needs a grasp that carries its whole weight
by friction, while the paper's unpeg tasks pivot "with respect to one of the vertices of
the hole". With ``every_proposal`` (``--explore``) every other edge tries the supported
pivots too, after the straight line and the pivot. In the sagittal plane (issue #17)
an object resting on nothing below it also tries to land (``land_samples``: lowered onto
the support, then pivoted or slid along it) after those, before the random tries; with
``ground_samples`` (off by default, by measurement) one resting on a support whose
straight line would end in the air first tries to end resting too. Every proposal is
collision-checked; the contact optimisation decides whether it can be executed.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Sequence

import numpy as np
from shapely.geometry import Point
from shapely.ops import unary_union

from vimiqp.geometry.surfaces import settle_poses, world_surfaces
from vimiqp.motion.edge import Edge
from vimiqp.motion.sampling import (
    Motion,
    Pose3,
    build_motion,
    contact_vertices,
    first_collision,
    lowered,
    nearest_target,
    pivot_motion,
    sample_target,
    sample_via,
    supported,
    vertex_supports,
)
from vimiqp.motion.try_order import goal_first, own_region_first, pivot_first
from vimiqp.options import MAX_TIME_SCALE, PlannerOptions
from vimiqp.scenario import Scenario

__all__ = ["Edge", "EdgeTries", "paced_for_fingers", "propose", "regrasp_steps", "settled",
           "with_rest"]

log = logging.getLogger(__name__)

_TRIES = ("straight", "pivot")
_AIRBORNE_TRIES = ("support0", "support1", "straight", "pivot")
_EVERY_TRY = ("straight", "pivot", "support0", "support1")  # --explore, on any other edge


def paced_for_fingers(scenario: Scenario, options: PlannerOptions) -> PlannerOptions:
    """The motion options with the object's step bounds cut so that no point of the
    object moves faster than the fingers may (issue #15: a finger sticking to a facet
    moves with it). A point at distance r from the body origin moves at most
    |dxy| + r |dtheta| in a step; each term gets half of the finger's reach per step
    (``max_speed dt`` times the inscribed polygon's cos(pi/16), less 1 % against the
    knots' rounding). Unchanged without a speed limit."""
    step = scenario.fingers.limits.step_reach(options.dt)
    if step is None:
        return options
    reach = 0.99 * step
    arm = max(math.hypot(x, y) for x, y in scenario.object.vertices)
    return options.with_overrides(
        max_step_translation=min(options.max_step_translation, reach / 2),
        max_step_rotation=min(options.max_step_rotation, reach / (2 * arm)))


def regrasp_steps(scenario: Scenario, options: PlannerOptions) -> int:
    """Rest steps before a motion on odd tries: ``dwell_steps``, or with a finger speed
    limit (issue #15) enough steps for a finger to cross the object, 2 R at the speed's
    inscribed-polygon reach per step (R: the object's radius about its centre of mass)."""
    per_step = scenario.fingers.limits.step_reach(options.dt)
    if per_step is None:
        return options.dwell_steps
    return max(options.dwell_steps, math.ceil(2 * scenario.object.radius / per_step))


class EdgeTries:
    """The motions of one edge's tries from one pose. A deterministic proposal (straight,
    pivot, support) is made once: the two tries of a pair differ only by the rest the
    planner adds before the odd one. Random tries draw from ``rng`` each time."""

    def __init__(self, edge: Edge, current: Pose3, rng: np.random.Generator) -> None:
        self.edge, self.current, self.rng = edge, current, rng
        kinds = _try_order(edge, current)
        # the deterministic motions draw nothing from rng, so making them now changes no
        # random try; a pivot's end is set by its turn, so it is known only once made
        self._made: dict[str, Motion | None] = {
            kind: settled(edge, current, propose(edge, kind, 0, current, rng)) for kind in kinds}
        # the pivot's trap (an object lifted off into the air) outweighs a shorter motion
        ordered = pivot_first(edge, current, goal_first(edge, kinds, self._made), self._made)
        self.kinds = own_region_first(edge, ordered, self._made)

    def kind(self, attempt: int) -> str:
        """straight, pivot, support0 / support1 (first / second support) or random."""
        return self.kinds[attempt // 2] if attempt // 2 < len(self.kinds) else "random"

    def motion(self, attempt: int) -> Motion | None:
        """The motion of try ``attempt``, or None if it would collide."""
        kind = self.kind(attempt)
        if kind == "random":
            return settled(self.edge, self.current,
                           propose(self.edge, kind, attempt, self.current, self.rng))
        return self._made[kind]

    def avoid(self, ends: Sequence[Pose3], spacing: float) -> None:
        """Draw later random targets at least ``spacing`` (m) from each of ``ends`` (body
        origins): they were given up after backtracking, and from about the same pose the
        rest fails again (docs/design.md, "Edges resampled")."""
        discs = unary_union([Point(x, y).buffer(spacing) for x, y, _ in ends])
        self.edge = dataclasses.replace(self.edge, avoid=discs)

    def next_kind(self, attempt: int, ends: Sequence[Pose3], spacing: float) -> int:
        """The first try after ``attempt`` of another kind than its own whose motion does
        not end within ``spacing`` (m) of one of ``ends`` (body origins given up): a
        deterministic motion's other try is the same motion after a rest, to the same end,
        and two kinds can end at the same pose (a landing and a straight line to a
        support). Random tries always qualify; ``avoid`` keeps their targets away."""
        kind, deterministic = self.kind(attempt), 2 * len(self.kinds)
        for nxt in range(attempt + 1, deterministic):
            other, motion = self.kind(nxt), self._made[self.kind(nxt)]
            if other != kind and not (motion is not None and _near(motion.target, ends, spacing)):
                return nxt
        return max(attempt + 1, deterministic)

    def targets_left(self) -> bool:
        """Whether a random try still has somewhere to end: the goal pose, or some of the
        target area outside the discs of ``avoid``."""
        return self.edge.goal or not self.edge.target_area.is_empty

    def slower(self, attempt: int, motion: Motion, scale: float) -> Motion | None:
        """Try ``attempt``'s motion along the same path with ``scale`` times the knots of
        each leg (``time_scale``; issue #17): accelerations shrink about as 1 / scale^2.
        A random try keeps its sampled intermediate and target poses (no new draw); None
        if the retimed motion would collide."""
        options = self.edge.options.with_overrides(
            time_scale=min(self.edge.options.time_scale * scale, MAX_TIME_SCALE))
        edge = dataclasses.replace(self.edge, options=options)
        kind = self.kind(attempt)
        if kind == "random":
            raw = build_motion(edge.free, edge.scenario.object, self.current, motion.via,
                               motion.target, motion.kind, options)
        else:  # the deterministic proposals draw nothing from rng
            raw = propose(edge, kind, attempt, self.current, self.rng)
        return settled(edge, self.current, raw)


def _near(target: Pose3, ends: Sequence[Pose3], spacing: float) -> bool:
    """Whether ``target``'s body origin lies within ``spacing`` (m) of one of ``ends``'."""
    return any(math.hypot(target[0] - x, target[1] - y) < spacing for x, y, _ in ends)


def propose(edge: Edge, kind: str, attempt: int, current: Pose3, rng: np.random.Generator
            ) -> Motion | None:
    """A motion of ``kind`` from ``current`` (``attempt`` seeds the random samples), or
    None if it would collide."""
    if kind == "pivot":
        return _pivot(edge, current)
    if kind == "land":
        return _land(edge, current)
    if kind == "ground":
        return _ground(edge, current)
    if kind.startswith("support"):
        return _support_pivot(edge, current, rank=int(kind[-1]))
    return _sample(edge, current, 0 if kind == "straight" else attempt, rng)


def settled(edge: Edge, current: Pose3, motion: Motion | None) -> Motion | None:
    """``motion`` with every knot that comes within ``contact_snap`` of a surface moved
    onto it (``vimiqp.geometry.surfaces``), so that a contact either touches or carries
    no force; the goal pose is kept exactly. If the settled knots would collide (a
    moved knot can cut a corner between knots), the motion is kept as sampled."""
    o = edge.options
    if motion is None or o.contact_snap <= 0:
        return motion
    shape = edge.scenario.object
    poses = settle_poses(shape, motion.poses, world_surfaces(edge.scenario.environment),
                         o.contact_snap, keep_last=edge.goal)
    if first_collision(edge.free, shape, current, poses) is not None:
        log.debug("settled knots collide: motion kept as sampled")
        return motion
    moved = float(np.max(np.abs(poses - motion.poses))) if len(poses) else 0.0
    log.debug("motion settled: knots moved by at most %.2e", moved)
    return Motion(poses, motion.via, tuple(float(v) for v in poses[-1]),  # type: ignore[arg-type]
                  motion.kind, motion.rest_at)


def with_rest(current: Pose3, motion: Motion, rest_steps: int) -> np.ndarray:
    """The knots of ``motion`` (K x 3, world frame) with ``rest_steps`` copies of its rest
    pose inserted after its first ``motion.rest_at`` knots: the starting pose ``current``
    when that is 0, else the knot where the motion first sets the object on a support.
    Why there: held in the air, two point fingers carry the whole weight and cannot change
    their grasp, so a rest in the air lets no finger move (4 % of such rested tries were
    accepted, docs/performance.md); resting on the support, the environment carries part
    of the weight while a finger moves (paper Sec. V's alternating sticking contacts)."""
    at = motion.rest_at
    pose = np.asarray(current, dtype=float) if at == 0 else motion.poses[at - 1]
    rest = np.repeat(pose.reshape(1, 3), rest_steps, axis=0)
    return np.vstack([motion.poses[:at], rest, motion.poses[at:]]).reshape(-1, 3)


def _try_order(edge: Edge, current: Pose3) -> tuple[str, ...]:
    """The deterministic tries, in pairs; random ones follow. An object in the sagittal
    plane that rests on nothing below it also tries to land (``_land``), after the other
    deterministic tries."""
    if not edge.options.pivot_samples:
        return ("straight",)
    sagittal = edge.scenario.plane == "sagittal"
    turning = edge.turns_from(current) and sagittal
    airborne = turning and not contact_vertices(edge.free, edge.scenario.object, current,
                                                edge.options.contact_snap)
    order: tuple[str, ...] = _AIRBORNE_TRIES if airborne else \
        _EVERY_TRY if edge.options.every_proposal else _TRIES
    if not (edge.options.land_samples and sagittal):
        return order
    if supported(edge.free, edge.scenario.object, current, edge.options.contact_snap):
        # a motion from a rest into the air, accepted, can leave the object where it cannot
        # be set down again (pull-hole-01): first try to end resting too; off by default,
        # since it led the sagittal unpeg off the paper's path (docs/performance.md)
        grounded = edge.options.ground_samples and _grounded_target(edge, current) is not None
        return ("ground", *order) if grounded else order
    if edge.goal and edge.options.goal_first and \
            supported(edge.free, edge.scenario.object, edge.scenario.goal.as_tuple(),
                      edge.options.contact_snap):
        # the goal rests on a support: set the object down first and move it resting, not
        # carried through the air onto it (goal_first; the T unpeg, docs/design.md)
        return ("land", *order)
    # after the deterministic tries, before the random ones (nearly all of which go through
    # the air): first, it undid the peg's deliberate lift (docs/performance.md)
    return (*order, "land")


def _pivot(edge: Edge, current: Pose3) -> Motion | None:
    """Turn about a vertex that touches the environment into the next region's slice
    (or to the goal's orientation, then straight to the goal)."""
    shape, o = edge.scenario.object, edge.options
    for vertex in contact_vertices(edge.free, shape, current, o.contact_snap):
        motion = _turn_about(edge, current, vertex)
        if motion is not None:
            return motion
    return None


def _support_pivot(edge: Edge, current: Pose3, rank: int) -> Motion | None:
    """Move straight, within the current region, to the ``rank``-th workable pose where an
    object vertex rests on an environment corner (``vertex_supports`` order), then turn
    about that corner as ``_pivot`` does; None when there are fewer."""
    shape, o = edge.scenario.object, edge.options
    found = 0
    supports = vertex_supports(edge.free, shape, current, edge.here.polygon.buffer(1e-6),
                               gravity=edge.scenario.plane == "sagittal")
    for support, corner in supports:
        approach = build_motion(edge.free, shape, current, current, support, "straight", o)
        if approach is None and max(abs(np.subtract(support, current))) > 1e-9:
            continue  # blocked (an empty approach means the object is already there)
        turn = _turn_about(edge, support, corner)
        if turn is None:
            continue
        if found == rank:
            if approach is None:  # already there: the start is the support
                return Motion(turn.poses, support, turn.target, "pivot")
            # from the air, an odd try rests on the corner, not before the approach
            airborne = not supported(edge.free, shape, current, o.contact_snap)
            return Motion(np.vstack([approach.poses, turn.poses]), support, turn.target,
                          "pivot", len(approach.poses) if airborne else 0)
        found += 1
    return None


def _land(edge: Edge, current: Pose3) -> Motion | None:
    """Set the object down, then move it resting on the environment (issue #17): lower it
    straight down onto what is below it, then pivot about a vertex it now rests on into
    the next slice (lowest vertex first; on to the goal on a goal edge), or, without a
    turn, slide it along the support to the goal or to the next region's nearest point,
    itself lowered onto the support. Held in the air, two point fingers carry the whole
    weight by friction (with mu = 0.1 a squeeze of five times the weight) and cannot
    regrasp; resting, the environment carries it and its friction helps, as in the
    paper's pivots and pushes (Sec. V). None if no such motion is collision-free."""
    scenario, o = edge.scenario, edge.options
    drop = lowered(edge.free, scenario.object, current)
    if drop is None:
        return None
    down = build_motion(edge.free, scenario.object, current, current, drop, "straight", o)
    if down is None:
        return None
    if edge.turns_from(current):
        rest = _pivot_lowest_first(edge, drop)
    else:
        rest = _slide(edge, drop)
    if rest is None:
        return None
    # an odd try rests where the object touches down (``with_rest``), not in the air
    return Motion(np.vstack([down.poses, rest.poses]), drop, rest.target, "pivot",
                  rest_at=len(down.poses))


def _ground(edge: Edge, current: Pose3) -> Motion | None:
    """From a pose that rests on the environment, to the next region's nearest point
    lowered onto the support, when that point is more than ``contact_snap`` in the air and
    its lowered pose lies in the next region: the motion then ends resting as it began,
    where the straight line would leave the object held in the air. Without a turn, the
    straight line; with one (a straight line in (x, y, theta) would sink a turning
    object's corner), a pivot about a vertex it rests on, lowest first, then a slide along
    the support. None otherwise (then it would be the straight line) or if it would
    collide; goal edges keep the goal."""
    shape, o = edge.scenario.object, edge.options
    target = _grounded_target(edge, current)
    if target is None:
        return None
    if abs(target[2] - current[2]) <= 1e-9:
        return build_motion(edge.free, shape, current, current, target, "straight", o)
    for vertex in _lowest_first(edge, current):
        turn = pivot_motion(edge.free, shape, current, vertex, target[2], o)
        if turn is None:
            continue
        if max(abs(np.subtract(target, turn.target))) <= 1e-9:
            return turn
        slide = build_motion(edge.free, shape, turn.target, turn.target, target, "straight", o)
        if slide is not None:
            return Motion(np.vstack([turn.poses, slide.poses]), turn.target, target, "pivot")
    return None


def _grounded_target(edge: Edge, current: Pose3) -> Pose3 | None:
    """``_ground``'s target, or None when it has none (see there)."""
    if edge.goal:
        return None
    target = _lowered_target(edge, current)
    if target is None or _nearest_target(edge, current)[1] - target[1] <= edge.options.contact_snap:
        return None
    return target


def _pivot_lowest_first(edge: Edge, start: Pose3) -> Motion | None:
    """``_turn_about`` each vertex touching at ``start``, lowest first (the support)."""
    for vertex in _lowest_first(edge, start):
        motion = _turn_about(edge, start, vertex)
        if motion is not None:
            return motion
    return None


def _lowest_first(edge: Edge, pose: Pose3) -> list[np.ndarray]:
    """The object's vertices touching the environment at ``pose``, lowest first: under
    gravity (-y) the ones it rests on come before those touching a wall or the ceiling."""
    vertices = contact_vertices(edge.free, edge.scenario.object, pose, edge.options.contact_snap)
    return sorted(vertices, key=lambda v: float(v[1]))


def _slide(edge: Edge, start: Pose3) -> Motion | None:
    """Straight along the support from ``start`` to the goal, or to the point of the
    regions' overlap nearest ``start``, lowered onto the support, which must lie in the
    next region."""
    scenario, o = edge.scenario, edge.options
    target = scenario.goal.as_tuple() if edge.goal else _lowered_target(edge, start)
    if target is None:
        return None
    if max(abs(np.subtract(target, start))) <= 1e-9:  # landed in place: nothing to slide
        return Motion(np.empty((0, 3)), start, start, "straight")
    return build_motion(edge.free, scenario.object, start, start, target, "straight", o)


def _nearest_target(edge: Edge, start: Pose3) -> Pose3:
    """The straight try's target: the point of the regions' overlap nearest ``start``."""
    overlap = edge.here.polygon.intersection(edge.there.polygon)
    return nearest_target(overlap, start, edge.there.theta)


def _lowered_target(edge: Edge, start: Pose3) -> Pose3 | None:
    """The point of the regions' overlap nearest ``start``, lowered onto the support;
    None unless it lies in the next region."""
    target = lowered(edge.free, edge.scenario.object, _nearest_target(edge, start))
    if target is None or not edge.there.polygon.buffer(1e-6).covers(Point(target[:2])):
        return None
    return target


def _turn_about(edge: Edge, start: Pose3, pivot: np.ndarray) -> Motion | None:
    """The pivot from ``start`` about ``pivot`` into the next region (or on to the goal)."""
    scenario, o = edge.scenario, edge.options
    motion = pivot_motion(edge.free, scenario.object, start, pivot, edge.theta, o)
    if motion is None:
        return None
    end = motion.target
    if edge.goal:
        rest = build_motion(edge.free, scenario.object, end, end, scenario.goal.as_tuple(),
                            "straight", o)
        if rest is None:
            return None
        return Motion(np.vstack([motion.poses, rest.poses]), end, rest.target, "pivot")
    return motion if edge.arrival(end) is not None else None


def _sample(edge: Edge, current: Pose3, attempt: int, rng: np.random.Generator
            ) -> Motion | None:
    """Sec. IV-B: a target in the regions' overlap (or the goal), an intermediate pose in
    the current region; try 0 is the straight line. On a goal edge that starts at the
    goal pose (a pivot can end exactly there), the straight line is one rest knot at the
    goal: there is nowhere to go, and a random try would carry the object away and back."""
    scenario, o = edge.scenario, edge.options
    target = scenario.goal.as_tuple() if edge.goal else \
        sample_target(edge.target_area, current, edge.there.theta, attempt, rng)
    if edge.goal and attempt == 0 and max(abs(np.subtract(target, current))) <= 1e-9:
        return Motion(np.array([target]), target, target, "straight")
    via, kind = sample_via(edge.here.polygon, current, target, attempt, rng, o)
    return build_motion(edge.free, scenario.object, current, via, target, kind, o)
