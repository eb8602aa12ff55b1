"""A proven lower bound on the whole plan's cost J from blocks of steps (issue #16 item 3).

One model over every step is too big to bound: on the unpeg's 53 steps HiGHS's MILP
root alone took 284 s (docs/performance.md). But J (paper Sec. IV-C) is a sum of terms
of one step each (squared forces, minus the cone margins beta) and of three consecutive
steps (squared finger accelerations), and every constraint couples at most consecutive
steps. Cut the plan into blocks of consecutive steps and drop what couples them (the
fingers' continuity and speed across a block's first step, and the acceleration terms
that reach back over it, which are squares and so never negative): each block is then
its own contact call without a boundary, and

    J* (whole plan) >= sum over blocks of J* (block) >= sum over blocks of bound (block).

Each block is a relaxation in three more ways, all of which keep the inequality:
- its torque is the one-piece McCormick envelope (``coarse_segments``), a relaxation of
  every finer envelope and of the exact torque;
- its fingers' box and free-space pieces are the whole plan's (a block's own box,
  computed from its poses only, would be smaller, i.e. tighter than the whole's);
- the object's kinematics are backward differences, so the first ``end`` poses give a
  block the same accelerations, contacts and cones as the whole plan has at its steps.

A block's bound is its outer-approximation masters' (``outer.outer_approximation``,
nothing polished: ``oa_iterations`` masters of at most ``mip_node_limit`` nodes, fewer
once ``BOUND_STALL`` in a row leave the bound where it was; counts, never the clock).
A block without one counts with the floor of J, every margin at its widest.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, replace
from typing import Literal

from vimiqp.contact.model import build_model
from vimiqp.contact.outer import BOUND_STALL, outer_approximation
from vimiqp.contact.problem import CtoProblem, build_problem
from vimiqp.scenario import Scenario
from vimiqp.solver import SolverSession

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Block:
    """Steps ``first``..``end``-1 of the plan and the lower bound proven on their J (None:
    none proven, the floor counted instead)."""

    first: int
    end: int
    bound: float | None


@dataclass(frozen=True)
class BlockBound:
    """The whole plan's lower bound on J (the cost's units), the sum over ``blocks`` of
    ``block_steps`` steps each (the last may be shorter); ``time_limit`` if the clock
    ended it (then ``bound`` is None)."""

    status: Literal["bounded", "time_limit"]
    bound: float | None
    block_steps: int
    blocks: tuple[Block, ...]


def block_lower_bound(scenario: Scenario, whole: CtoProblem, block_steps: int,
                      deadline: float, solver: str = "highs") -> BlockBound:
    """Bound J over every step of ``whole`` (the whole plan's cost call, first step 0)
    by blocks of ``block_steps`` steps, by ``deadline`` (a ``time.perf_counter()``
    reading)."""
    blocks: list[Block] = []
    for first in range(whole.first_step, len(whole.poses), block_steps):
        end = min(first + block_steps, len(whole.poses))
        problem = _block_problem(scenario, whole, first, end)
        bound = _bound(problem, deadline, solver)
        if time.perf_counter() >= deadline:
            return BlockBound("time_limit", None, block_steps, tuple(blocks))
        log.debug("block %d-%d: bound %s", first, end - 1, bound)
        blocks.append(Block(first, end, bound))
    total = sum(b.bound if b.bound is not None else _floor(whole, b.end - b.first)
                for b in blocks)
    return BlockBound("bounded", total, block_steps, tuple(blocks))


def _block_problem(scenario: Scenario, whole: CtoProblem, first: int, end: int
                   ) -> CtoProblem:
    """Steps first..end-1 alone, without a boundary, on the one-piece envelope, inside the
    whole plan's finger box and free-space pieces."""
    o = whole.options
    block = build_problem(scenario, whole.poses[:end],
                          o.with_overrides(mccormick_segments=o.coarse_segments),
                          first_step=first, with_cost=True)
    return replace(block, bounds=whole.bounds, world_pieces=whole.world_pieces)


def _bound(problem: CtoProblem, deadline: float, solver: str) -> float | None:
    if time.perf_counter() >= deadline:
        return None
    h = build_model(problem)
    session = SolverSession(h.model, solver, problem.options.mip_node_limit)
    return outer_approximation(h, problem, session, deadline, stall=BOUND_STALL)[1]


def _floor(problem: CtoProblem, steps: int) -> float:
    """The least J of ``steps`` steps: no force, no acceleration, every finger's margin
    beta at its widest (``CtoProblem.widest_margin``)."""
    return -problem.options.weight_margin * problem.widest_margin * problem.fingers * steps
