"""Reorderings of an edge's deterministic tries once their motions are made (issue #17):
a resting object's turn pivots first where the straight line would lift it off
(``pivot_first``), and tries that end in a sibling region come after those that end in
the edge's own region (``own_region_first``). See docs/design.md, "Motion level and
search". Poses are (x, y, theta) in metres and radians, world frame."""

from __future__ import annotations

from vimiqp.motion.edge import Edge
from vimiqp.motion.sampling import Motion, Pose3, contact_vertices, rests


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
