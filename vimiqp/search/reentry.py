"""How the forward pass (vimiqp.search.forward) enters a backtracked region again: the
frames of its stack, another motion of the edge that reached the region (``resample``,
``planner.edge_resamples``) and another grasp of that motion (``regrasp``,
``planner.arrival_regrasps``). Both count work and never look at the clock."""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

from vimiqp.motion.proposals import EdgeTries
from vimiqp.search.state import Search
from vimiqp.search.windows import regrasp_arrival

log = logging.getLogger(__name__)

# A resampled edge's later random targets keep this far (a fraction of the object's
# radius) from every end already given up on it: a sliver of a region gives ends 1-3 mm
# apart (the corridor), and from about the same pose the rest fails again
# (docs/design.md, "Edges resampled").
RESAMPLE_SPACING = 0.1
# A backtracked region is arrived at again with another grasp only if at most this many
# levels of regions were searched below it (``regrasp``): 1 lets a region whose successor
# was a dead end arrive again (pivot-corner-03: solved, exhausted without), and keeps the
# corridor from searching its deep subtrees twice (docs/performance.md, session 23).
REGRASP_HEIGHT = 1


@dataclass
class EdgeRun:
    """One edge's tries from one pose (region i's last pose, into region j or the goal):
    where its next try starts, how often the contact level rejected it, and the ends of
    its accepted motions given up. The frame an accepted motion leaves keeps it, so that
    if the region it reached is backtracked out of, the edge goes on with its next
    motions (``planner.edge_resamples``)."""

    tries: EdgeTries  # its edge is ``tries.edge``
    next_attempt: int = 0
    rejected: int = 0  # motions the contact level turned down on this edge
    resamples: int = 0  # times it went on after the region it reached was backtracked
    given_up: list[tuple[float, float, float]] = field(default_factory=list)  # their ends


@dataclass
class Frame:
    """One node of the forward pass: its region, the trajectory length on arrival, the
    successors tried from it, the edges it may go on with (by successor), and the edge
    that reached it (the parent's successor and its run; None for the start)."""

    region: int
    length: int
    tried: set[int] = field(default_factory=set)
    resume: dict[int, EdgeRun] = field(default_factory=dict)
    via: tuple[int, EdgeRun] | None = None
    # the grasps of the arrival's last step given up on (``regrasp``), and the height of
    # the subtree searched below it (0: no motion out of it was accepted)
    given_up_grasps: tuple[tuple[int | None, ...], ...] = ()
    height: int = 0


def regrasp(search: Search, stack: list[Frame], frame: Frame) -> bool:
    """Every successor of ``frame`` failed from the grasp its motion arrived with: solve
    that motion's contacts again with the grasp of its last step forbidden (and the ones
    given up before), at most ``arrival_regrasps`` times per arrival. If it has other
    contacts, the frame is pushed back with them and its successors are tried afresh.
    Why: the contact level returns the first feasible schedule, and a later motion can
    fail only for the grasp it starts from, a finger caught under an object it has to
    set down (docs/design.md, "Arrival regrasps"). Only a frame with at most
    ``REGRASP_HEIGHT`` levels searched below it: a deeper one would search its whole
    subtree again (the corridor: 119 calls to a timeout instead of 56 to a plan)."""
    if frame.via is None or frame.height > REGRASP_HEIGHT or \
            len(frame.given_up_grasps) >= search.options.arrival_regrasps:
        return False
    search.trajectory.truncate(frame.length)
    given_up = (*frame.given_up_grasps, search.trajectory.grasp(frame.length - 1))
    if not regrasp_arrival(search, stack[-1].length, frame.length, given_up):
        log.debug("region %d: no other grasp to arrive with", frame.region)
        return False
    search.arrivals_regrasped += 1
    _forget_subtree(search, stack, frame)
    stack.append(Frame(frame.region, frame.length, via=frame.via, given_up_grasps=given_up))
    log.debug("region %d: arrived again with grasp %s instead of %s", frame.region,
              search.trajectory.grasp(frame.length - 1), given_up)
    return True


def resample(search: Search, stack: list[Frame], frame: Frame) -> bool:
    """Reopen the edge that reached ``frame`` (popped, every successor failed) for its
    next motions, at most ``edge_resamples`` times per edge and within ``max_samples``.
    Why: the motion it accepted fixed the pose and contacts that everything after it
    started from, and another sample of the same edge may end where the rest can go on
    (peg seed 1, docs/design.md "Edges resampled"). The popped region's subtree is
    forgotten: its dead edges were dead from the pose that is given up."""
    if frame.via is None:
        return False
    j, run = frame.via
    o = search.options
    accepted = run.next_attempt - 1
    # a deterministic proposal's next try is the same motion after a rest, to the same
    # pose: a random sample's next try ends elsewhere, a deterministic one's edge goes on
    # with its next kind of motion (``resample_deterministic``)
    deterministic = run.tries.kind(accepted) != "random"
    if (deterministic and not o.resample_deterministic) or run.resamples >= o.edge_resamples:
        return False
    x, y, theta = (float(v) for v in search.trajectory.poses[frame.length - 1])
    spacing = RESAMPLE_SPACING * search.scenario.object.radius
    ends = [*run.given_up, (x, y, theta)]  # where the accepted motion ended, and earlier
    after = run.tries.next_kind(accepted, ends, spacing) if deterministic else run.next_attempt
    if after >= o.max_samples:  # next_kind never goes back: after >= run.next_attempt
        return False
    run.resamples += 1
    run.next_attempt = after
    run.given_up = ends
    run.tries.avoid(ends, spacing)
    search.edges_resampled += 1
    parent = stack[-1]
    parent.tried -= {j, frame.region}
    parent.resume[j] = run
    _forget_subtree(search, stack, frame)
    log.debug("edge %d -> %d resampled from try %d", parent.region, j, run.next_attempt)
    return True


def _forget_subtree(search: Search, stack: list[Frame], frame: Frame) -> None:
    """Drop the dead edges found below ``frame`` (popped from ``stack``): they were dead
    from an arrival (pose, contacts) that is given up."""
    below = tuple(f.region for f in stack) + (frame.region,)
    search.dead = {d for d in search.dead if d[0][:len(below)] != below}
