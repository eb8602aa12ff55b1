"""The mutable bookkeeping of one search (vimiqp.search.forward's forward pass, and the
contact level alone in ``plan_contacts``), shared with the contact calls of
``vimiqp.search.windows``. Local to one call of ``plan``: nothing in it outlives it."""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from vimiqp.contact import CtoResult
from vimiqp.options import PlannerOptions
from vimiqp.roadmap import Roadmap, RoadmapValues
from vimiqp.scenario import Scenario
from vimiqp.search.plan_cost import PlanCost
from vimiqp.search.screening import ScreenTally
from vimiqp.search.trajectory import Trajectory

Progress = Callable[[dict[str, Any]], None]


class OutOfTime(Exception):
    """Raised inside the search when the time limit is reached (caught in ``plan``)."""


@dataclass
class Search:
    """Mutable bookkeeping of one search (local to ``plan``; ``plan_contacts`` uses its
    contact level alone, without a roadmap)."""

    scenario: Scenario
    options: PlannerOptions
    roadmap: Roadmap | None
    values: RoadmapValues | None
    rng: np.random.Generator
    deadline: float
    progress: Progress | None
    free: Any = None
    trajectory: Trajectory = field(default_factory=Trajectory)
    # Failed edges, keyed by the region path that reached them: an edge that failed from
    # one arrival (pose, contacts) may work from another, so it is only dead on that path.
    dead: set[tuple[tuple[int, ...], int]] = field(default_factory=set)
    failures: Counter[str] = field(default_factory=Counter)
    cto_calls: int = 0
    cto_build: float = 0.0
    cto_solve: float = 0.0
    motion_time: float = 0.0
    nodes_explored: int = 0
    edges_tried: int = 0
    samples_tried: int = 0
    edges_given_up: int = 0  # after ``edge_rejections`` rejected motions (forward.py)
    edges_resampled: int = 0  # reopened after the region they reached was backtracked
    arrivals_regrasped: int = 0  # motions whose contacts were solved again (reentry.py)
    final: CtoResult | None = None
    whole: PlanCost | None = None  # the final cost over the whole plan
    windows_kept: int = 0
    windows_polished: int = 0
    worst_torque: float | None = None  # of m g R, over the kept windows
    last_status: str = ""  # how the last rejected contact call ended (plan_contacts)
    screen: ScreenTally = field(default_factory=ScreenTally)  # the quasi-static screen

    def graph(self) -> tuple[Roadmap, RoadmapValues]:
        """The roadmap and its values (only the forward pass asks, and ``plan`` sets them)."""
        assert self.roadmap is not None and self.values is not None
        return self.roadmap, self.values

    def remaining(self) -> float:
        left = self.deadline - time.perf_counter()
        if left <= 0:
            raise OutOfTime
        return left
