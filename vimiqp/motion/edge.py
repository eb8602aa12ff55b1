"""One edge of the forward pass as the motion level sees it (paper Sec. IV-B): the
regions it leaves and enters, and the regions of the entered slice a pivot may end in
instead (issue #17). Positions are body-origin positions (m), world frame."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from shapely.geometry import Point
from shapely.geometry.base import BaseGeometry

from vimiqp.motion.sampling import Pose3
from vimiqp.options import PlannerOptions
from vimiqp.roadmap import Region
from vimiqp.scenario import Scenario


@dataclass(frozen=True)
class Edge:
    """One edge of the forward pass: from region ``here`` into ``there`` (for the final
    motion to the goal pose, both are the goal region and ``goal`` is set)."""

    scenario: Scenario
    options: PlannerOptions
    free: BaseGeometry
    here: Region
    there: Region
    goal: bool
    # Regions of ``there``'s slice that the search may enter from ``here`` instead: a
    # pivot turns about a fixed vertex, so where it ends is set by the turn, not chosen,
    # and may fall in another convex piece of the same slice (the resting part of it)
    siblings: tuple[Region, ...] = ()
    # Whether ``there`` is the region the final motion to the goal pose starts from
    enters_goal_region: bool = False
    # Where a random try's target must not fall (body-origin positions, m): discs about
    # the ends the search gave up after backtracking (vimiqp.search.reentry.resample)
    avoid: BaseGeometry | None = None

    @cached_property
    def target_area(self) -> BaseGeometry:
        """Where a random try's target is drawn (Sec. IV-B): the overlap of ``here`` and
        ``there``, less ``avoid``."""
        overlap = self.here.polygon.intersection(self.there.polygon)
        return overlap if self.avoid is None else overlap.difference(self.avoid)

    def arrival(self, pose: Pose3) -> Region | None:
        """The region, ``there`` first, then a sibling, whose polygon covers the body
        origin of ``pose`` (within 1e-6 m); None if none does."""
        point = Point(pose[0], pose[1])
        return next((r for r, area in self._arrival_areas if area.covers(point)), None)

    @cached_property
    def _arrival_areas(self) -> tuple[tuple[Region, BaseGeometry], ...]:
        """``there`` and the siblings, each with its polygon grown by 1e-6 m: buffered
        once per edge, since every pivot and try-order test asks."""
        return tuple((r, r.polygon.buffer(1e-6)) for r in (self.there, *self.siblings))

    def turns_from(self, pose: Pose3) -> bool:
        """Whether the edge turns an object at ``pose`` (its orientation is not ``theta``)."""
        return abs(self.theta - pose[2]) > 1e-9

    @property
    def theta(self) -> float:
        """The orientation (rad) the edge turns to: the goal's on the final edge, else
        the next region's slice."""
        return self.scenario.goal.theta if self.goal else self.there.theta

    def arrival_index(self, pose: Pose3) -> int:
        """The roadmap index of ``arrival(pose)``; ``there``'s if no region covers it."""
        region = self.arrival(pose)
        return self.there.index if region is None else region.index
