"""The quasi-static screen in the forward pass (issue #17, items 2 and 3).

A sampled motion goes to the contact optimisation only if every knot passes the screen of
``vimiqp.contact.screen`` (a necessary condition: the contact level would reject a motion
that fails it). A motion that fails only because of its inertial load (the failing knot
balances with a = 0 and alpha = 0) is retried along the same path with twice the knots,
``screen_retimes`` times at most (deterministic: no clock, no random draw), before the
sample is thrown away. ``screen_knots: false`` switches both off.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np

from vimiqp.contact.screen import screen_motion
from vimiqp.motion.proposals import EdgeTries, with_rest
from vimiqp.motion.sampling import Motion
from vimiqp.options import PlannerOptions
from vimiqp.planfile import ScreenStats
from vimiqp.scenario import Scenario

log = logging.getLogger(__name__)

SCREENED_OUT = "quasi-static screen"  # the rejection reason of a motion screened out


@dataclass
class ScreenTally:
    """What the screen did in one search (mutable, local to the search): knot LPs
    solved (``knots``), motions discarded, slower retries proposed and those of them that
    passed, and the time (s) spent screening."""

    knots: int = 0
    screened_out: int = 0
    retimed: int = 0
    retimed_passed: int = 0
    time_s: float = 0.0

    def stats(self) -> ScreenStats:
        return ScreenStats(knots_screened=self.knots, motions_screened_out=self.screened_out,
                           motions_retimed=self.retimed,
                           retimed_motions_passed=self.retimed_passed, screen_time_s=self.time_s)


def screened(scenario: Scenario, options: PlannerOptions, tries: EdgeTries, attempt: int,
             motion: Motion, history: np.ndarray, dwell: int,
             tally: ScreenTally) -> Motion | None:
    """``motion`` (or a slower one along its path) if it passes the screen with
    ``dwell`` rest knots where the motion rests (``with_rest``); None if it fails.
    ``history`` is the trajectory's last poses (at most two, the current pose last), so
    that the knots' finite differences are the contact level's."""
    if not options.screen_knots:
        return motion
    t0 = time.perf_counter()
    try:
        scale = 1.0
        for retime in range(options.screen_retimes + 1):
            poses = np.vstack([history, with_rest(tuple(history[-1]), motion, dwell)])
            verdict = screen_motion(scenario, poses, len(history), options)
            tally.knots += verdict.knots
            if verdict.passed:
                tally.retimed_passed += int(retime > 0)
                return motion
            log.debug("screen: try %d fails at knot %d (%s)", attempt,
                      (verdict.failed_step or 0) - len(history),
                      "inertial" if verdict.inertial else "at rest too")
            if not verdict.inertial or retime == options.screen_retimes:
                break
            scale *= 2
            slower = tries.slower(attempt, motion, scale)
            tally.retimed += 1
            if slower is None:
                break
            motion = slower
        tally.screened_out += 1
        return None
    finally:
        tally.time_s += time.perf_counter() - t0
