"""No-good cuts on the last step's grasp (``CtoProblem.forbidden_grasps``,
contact/model.py ``add_forbidden_grasps``): the search's arrival regrasps.

Scene: the 0.2 m square of tests/scenes.py lifted in the air by two fingers, whose
contact call has several grasps that hold it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from tests.scenes import lift as _lift
from tests.scenes import square_scenario as _scenario
from vimiqp.contact import CtoResult, build_problem, solve_cto
from vimiqp.contact.decode import step_residuals
from vimiqp.contact.problem import CtoProblem
from vimiqp.options import PlannerOptions

Grasp = tuple[int | None, ...]


def _solve(forbidden: tuple[Grasp, ...] = ()) -> tuple[CtoProblem, CtoResult]:
    problem = build_problem(_scenario(), _lift(6), PlannerOptions())
    problem = replace(problem, forbidden_grasps=forbidden)
    return problem, solve_cto(problem, 60.0)


def _last_grasp(result: CtoResult) -> Grasp:
    assert result.solution is not None
    return tuple(None if f < 0 else int(f) for f in result.solution.facets[:, -1])


@pytest.mark.slow
def test_a_forbidden_grasp_and_its_mirror_are_not_held_at_the_last_step() -> None:
    _, first = _solve()
    assert first.status == "feasible"
    held = _last_grasp(first)
    problem, again = _solve((held,))
    assert again.status == "feasible"  # other grasps hold the square too
    other = _last_grasp(again)
    assert other not in (held, held[::-1])  # interchangeable fingers: the mirror is out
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
