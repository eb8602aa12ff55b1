"""The final cost over the whole plan (paper Sec. IV-C's J; issue #16 item 3).

The forward search checks each sampled motion for feasibility in windows of a few steps,
so the plan it stitches together is exact but its cost J was never optimised as a whole.
With the object motion fixed, this stage solves one contact call over every step with J,
started from the plan's own contacts (``vimiqp.contact.outer.improve_known``): with their
facets and contact points pinned the free fingers' pieces are found, the exact QP at those
points and the cost descent over them lower J (by cutting-plane LPs: HiGHS's QP solver
does not finish the whole plan's QP), and ``plan_cost_rounds`` masters over the whole
plan or ``plan_cost_bound_steps`` blocks of steps (``vimiqp.contact.bound``; neither by
default) bound it from below. It is anytime and deterministic: the plan is kept unless the call
returns cheaper contacts with exact torques, and every budget is a count (descent rounds,
cutting planes, masters of at most ``mip_node_limit`` nodes), never the clock.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, replace

import numpy as np

from vimiqp.contact import (
    BlockBound,
    ContactSolution,
    CtoProblem,
    CtoResult,
    block_lower_bound,
    build_problem,
    solve_cto,
)
from vimiqp.contact.cost import relative_gap, solution_cost
from vimiqp.contact.problem import KnownContacts
from vimiqp.options import PlannerOptions
from vimiqp.planfile import FinalCto
from vimiqp.scenario import Scenario
from vimiqp.search.exactness import exact_enough
from vimiqp.search.trajectory import StepContacts, Trajectory

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class PlanCost:
    """The whole-plan cost call and what it gave: J (the cost's units) of the plan
    before and after, the best lower bound (the call's masters' or the blocks') and the
    relative gap (None: no bound), and the block bound if one was asked for."""

    result: CtoResult
    steps: int
    start_objective: float
    objective: float
    lower_bound: float | None
    gap: float | None
    improved: bool
    blocks: BlockBound | None = None

    @property
    def status(self) -> str:
        """``time_limit`` if the clock ended the call or its block bound, else the call's."""
        if self.blocks is not None and self.blocks.status == "time_limit":
            return "time_limit"
        return self.result.status

    def final_cto(self) -> FinalCto:
        """The plan file's record of it (``stats.search.final_cto``)."""
        r = self.result
        kept = self.improved
        return FinalCto(objective=self.objective, lower_bound=self.lower_bound, gap=self.gap,
                        torque_residual=r.torque_residual if kept else None,
                        polished=r.polished if kept else False, steps=self.steps,
                        whole_plan=True, start_objective=self.start_objective,
                        improved=self.improved,
                        bound_block_steps=None if self.blocks is None else
                        self.blocks.block_steps)


def optimise_plan_cost(scenario: Scenario, trajectory: Trajectory, options: PlannerOptions,
                       deadline: float) -> PlanCost:
    """Optimise J over every step of a solved ``trajectory`` (poses fixed) by
    ``deadline`` (a ``time.perf_counter()`` reading); store the cheaper contacts in it if
    the call found some.

    A call (or block bound) that reaches the clock has status ``time_limit`` and changes
    nothing: the caller ends the command, as for any contact call."""
    problem = _whole_plan_problem(scenario, trajectory, options)
    before = solution_cost(problem, _stitched_solution(trajectory, problem))
    left = deadline - time.perf_counter()
    result = solve_cto(problem, left, options.solver) if left > 0 else \
        CtoResult("time_limit", None)
    bound = result.lower_bound if result.status == "feasible" else None
    after = before
    if result.status == "feasible" and result.solution is not None \
            and exact_enough(scenario, options, result):
        after = solution_cost(problem, result.solution)
    improved = after < before
    if improved and result.solution is not None:
        trajectory.store(problem, result.solution, 0)
    objective = min(after, before)
    blocks = None
    if options.plan_cost_bound_steps > 0 and result.status != "time_limit":
        blocks = block_lower_bound(scenario, problem, options.plan_cost_bound_steps, deadline,
                                   options.solver)
        if blocks.bound is not None:
            bound = blocks.bound if bound is None else max(bound, blocks.bound)
    log.debug("whole-plan cost over %d steps: J %.6g -> %.6g, bound %s (%s)",
              len(problem.steps), before, objective, bound, result.status)
    return PlanCost(result, len(problem.steps), before, objective, bound,
                    relative_gap(objective, bound), improved, blocks)


def _whole_plan_problem(scenario: Scenario, trajectory: Trajectory, options: PlannerOptions
                        ) -> CtoProblem:
    """Every step optimised, with J, started from the plan's own facet schedule."""
    problem = build_problem(scenario, trajectory.array(),
                            options.with_overrides(qp_by_cutting_planes=True), first_step=0,
                            with_cost=True)
    steps = _solved(trajectory)
    known = KnownContacts(
        facets=tuple(tuple(step.fingers[c].facet for step in steps)
                     for c in range(scenario.fingers.count)),
        s=tuple(tuple(step.s[c] for step in steps) for c in range(scenario.fingers.count)))
    return replace(problem, start=known)


def _stitched_solution(trajectory: Trajectory, problem: CtoProblem) -> ContactSolution:
    """The plan's contacts (from its windows) as one solution of ``problem``."""
    steps = _solved(trajectory)
    positions = np.array([[f.position for f in step.fingers] for step in steps])
    forces = np.array([[f.force for f in step.fingers] for step in steps])
    facets = np.array([[-1 if f.facet is None else f.facet for f in step.fingers]
                       for step in steps])
    s = np.array([step.s for step in steps])
    empty = np.zeros((0, 2))
    return ContactSolution(problem.first_step, positions.transpose(1, 0, 2),
                           forces.transpose(1, 0, 2), facets.T, s.T, empty, empty)


def _solved(trajectory: Trajectory) -> list[StepContacts]:
    """Every step's contacts (a solved trajectory has them all)."""
    contacts = [c for c in trajectory.contacts if c is not None]
    assert len(contacts) == len(trajectory), "a solved trajectory has every step's contacts"
    return contacts
