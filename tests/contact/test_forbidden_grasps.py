"""No-good cuts on the last step's grasp (``CtoProblem.forbidden_grasps``,
contact/model_regrasp.py ``add_forbidden_grasps``): the search's arrival regrasps.

Scene: the 0.2 m square of tests/scenes.py lifted in the air by two fingers, whose
contact call has several grasps that hold it.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from tests.scenes import lift as _lift
from tests.scenes import square_scenario as _scenario
from vimiqp.contact import CtoResult, build_problem, solve_cto
from vimiqp.contact.decode import step_residuals
from vimiqp.contact.problem import CtoProblem, Grasp
from vimiqp.options import PlannerOptions


def _solve(forbidden: tuple[Grasp, ...] = (), spacing: float = 0.0
           ) -> tuple[CtoProblem, CtoResult]:
    options = PlannerOptions(regrasp_spacing=spacing)
    problem = build_problem(_scenario(), _lift(6), options)
    problem = replace(problem, forbidden_grasps=forbidden)
    return problem, solve_cto(problem, 60.0)


def _last_grasp(result: CtoResult) -> Grasp:
    assert result.solution is not None
    sol = result.solution
    return tuple(None if f < 0 else (int(f), float(s))
                 for f, s in zip(sol.facets[:, -1], sol.s[:, -1], strict=True))


def _facets(grasp: Grasp) -> tuple[int | None, ...]:
    return tuple(None if hold is None else hold[0] for hold in grasp)


@pytest.mark.slow
def test_a_forbidden_grasp_and_its_mirror_are_not_held_at_the_last_step() -> None:
    _, first = _solve()
    assert first.status == "feasible"
    held = _last_grasp(first)
    problem, again = _solve((held,))
    assert again.status == "feasible"  # other grasps hold the square too
    facets, other = _facets(held), _facets(_last_grasp(again))
    assert other not in (facets, facets[::-1])  # interchangeable fingers: the mirror is out
    force, torque = step_residuals(problem, again.solution)  # type: ignore[arg-type]
    assert float(np.max(np.abs(torque))) <= problem.options.torque_tolerance * \
        problem.torque_scale
    assert float(np.max(np.abs(force))) < 1e-6


@pytest.mark.slow
def test_forbidding_every_grasp_that_holds_it_is_infeasible() -> None:
    forbidden: tuple[Grasp, ...] = ()
    for _ in range(12):  # the square has 4 facets: at most 15 grasps of two fingers
        _, result = _solve(forbidden)
        if result.status != "feasible":
            break
        forbidden = (*forbidden, _last_grasp(result))
    assert result.status == "infeasible"  # a proof: no other grasp holds it in the air
    assert len(forbidden) >= 2

    # Forbidden only within 5 cm of where they held (the square's facets are 0.2 m), the
    # same facets hold it again, each grasp with some finger at least 5 cm from its point.
    spacing = 0.05
    problem, again = _solve(forbidden, spacing)
    assert again.status == "feasible"
    grasp = _last_grasp(again)
    given_up_facets = {_facets(g) for g in forbidden} | {_facets(g)[::-1] for g in forbidden}
    assert _facets(grasp) in given_up_facets  # no other facets hold it (proven above)
    length = float(problem.facet_length[0])
    for given_up in forbidden:
        for mirror in (given_up, given_up[::-1]):
            assert any(_held_apart(new, old, length) >= spacing - 1e-6
                       for new, old in zip(grasp, mirror, strict=True))


def _held_apart(new, old, facet_length: float) -> float:
    """How far apart two holds are along their facet (m); infinite on different facets."""
    if new is None or old is None:
        return 0.0 if new is old else math.inf
    return abs(new[1] - old[1]) * facet_length if new[0] == old[0] else math.inf
