"""Reorderings of an edge's deterministic tries once their motions are made (issue #17):
into the goal's region, the tries from whose end the goal is one free straight line go
first, shortest first (``goal_first``); a resting object's turn pivots first where the
straight line would lift it off (``pivot_first``, applied after it); and tries that end
in a sibling region come after those that end in the edge's own region
(``own_region_first``). See docs/design.md, "Motion level and search". Poses are
(x, y, theta) in metres and radians, world frame."""

from __future__ import annotations

from vimiqp.motion.edge import Edge
from vimiqp.motion.sampling import Motion, Pose3, build_motion, contact_vertices, rests


def pivot_first(edge: Edge, current: Pose3, kinds: tuple[str, ...],
                made: dict[str, Motion | None]) -> tuple[str, ...]:
    """``kinds`` with the pivot moved first (``pivot_first``) when, in the sagittal plane,
    a turn of an object that touches the environment would pivot it to a rest where it
    stands on its own (``rests``: the fingers are free there) while the straight line
    would leave it touching nothing: that line turns it about its centre, so it lifts it
    off into the air, where two fingers can neither regrasp nor set it down (block-pivot
    seed 1, docs/design.md). Otherwise the order stays: the sagittal unpeg's straight turn
    over the rim of the hole, into the air, is the paper's path, and the pivot there
    ends leaning into the hole."""
    o = edge.options
    straight, pivot = made.get("straight"), made.get("pivot")
    if not (o.pivot_first and pivot is not None and straight is not None
            and edge.scenario.plane == "sagittal" and edge.turns_from(current)):
        return kinds
    free, shape = edge.free, edge.scenario.object
    if not contact_vertices(free, shape, current, o.contact_snap) or \
            contact_vertices(free, shape, straight.target, o.contact_snap) or \
            not rests(free, shape, pivot.target):
        return kinds
    return ("pivot", *(k for k in kinds if k != "pivot"))


def own_region_first(edge: Edge, kinds: tuple[str, ...],
                     made: dict[str, Motion | None]) -> tuple[str, ...]:
    """``kinds`` with the tries whose motion ends in a sibling of the edge's region moved
    after the others (order kept within each group): a motion into the region the values
    chose comes first. A supported pivot into a sibling, tried first, led the T unpeg off
    its path (docs/design.md)."""
    def in_sibling(kind: str) -> bool:
        motion = made[kind]
        region = None if edge.goal or motion is None else edge.arrival(motion.target)
        return region is not None and region.index != edge.there.index
    return tuple(k for k in kinds if not in_sibling(k)) + tuple(k for k in kinds if in_sibling(k))


def goal_first(edge: Edge, kinds: tuple[str, ...],
               made: dict[str, Motion | None]) -> tuple[str, ...]:
    """``kinds`` with the tries moved first whose motion ends in the edge's region, when
    that is the region the final motion starts from (``goal_first``), and from whose end
    the straight line to the goal pose is free: shortest first (the motion's knots plus
    the goal line's), the others after them in their order. Between such tries the
    values (Sec. IV-A) cannot choose, since each leaves one straight line to the goal;
    the shorter asks less of the grasp and of the contact level. In the T unpeg (seed 0)
    the supported pivots, first because the object touches nothing, went down towards
    the hole's floor in 19-20 knots and were proven infeasible or ran into the work
    limit four times, about 110 s of a 149-s plan; the 3-knot straight turn in the air
    after them took 1.2 s (docs/design.md, "Towards the goal")."""
    o = edge.options
    if not (o.goal_first and edge.enters_goal_region) or edge.goal:
        return kinds
    lengths = {kind: _length_to_goal(edge, made.get(kind)) for kind in kinds}
    seeing = sorted((k for k in kinds if lengths[k] is not None),
                    key=lambda k: lengths[k] or 0)  # stable: ties keep their order
    return (*seeing, *(k for k in kinds if lengths[k] is None))


def _length_to_goal(edge: Edge, motion: Motion | None) -> int | None:
    """Knots of ``motion`` plus those of the straight line from its end to the goal pose;
    None if it does not end in the edge's region or that line collides."""
    if motion is None or edge.arrival(motion.target) is not edge.there:
        return None
    end, goal = motion.target, edge.scenario.goal.as_tuple()
    if max(abs(a - b) for a, b in zip(end, goal, strict=True)) <= 1e-9:
        return len(motion.poses)
    line = build_motion(edge.free, edge.scenario.object, end, end, goal, "straight", edge.options)
    return None if line is None else len(motion.poses) + len(line.poses)
