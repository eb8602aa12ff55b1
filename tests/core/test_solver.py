"""The solver adapter (vimiqp.solver) against HiGHS behaviour the contact level relies on."""

from __future__ import annotations

import math
import os
import signal
import threading
import time

import numpy as np
import pyomo.environ as pyo
import pytest

from tests.scenes import square_scenario as _scenario
from vimiqp.contact import build_model, build_problem
from vimiqp.contact.handles import ModelHandles
from vimiqp.options import PlannerOptions
from vimiqp.solver import PYOMO_HIGHS, SolverSession
from vimiqp.solver.interrupt import MIP_BACKSTOP


def _carry(steps: int) -> np.ndarray:
    """The square lifted while it drifts and turns: a schedule MILP that takes seconds."""
    u = np.linspace(0.0, 1.0, steps)
    return np.stack([0.1 - 0.3 * u, 0.4 + 0.01 * np.sin(math.pi * u),
                     math.radians(10.0) * np.sin(math.pi * u / 2)], axis=1)


def _pin_facets(model, facets: tuple[int, int]) -> None:  # noqa: ANN001 - a pyomo model
    for (c, f, _t), v in model.T.items():
        value = 1.0 if f == facets[c] else 0.0
        v.setlb(value)
        v.setub(value)


@pytest.mark.slow
def test_time_limit_is_per_solve_not_per_session() -> None:
    """HiGHS's run clock adds up over a session's runs; a later solve must still get its
    own time (it used to stop at once after a long first solve)."""
    options = PlannerOptions(mccormick_segments=1)
    problem = build_problem(_scenario(), _carry(40), options)
    model = build_model(problem).model
    session = SolverSession(model)
    first = session.solve(time_limit=1.0, rel_gap=1e-9)
    assert first.seconds >= 0.9 or first.status == "optimal"
    for v in model.component_data_objects(pyo.Var):
        if v.is_binary():
            v.domain = pyo.Reals  # its LP relaxation: a few hundred simplex iterations
    second = session.solve(time_limit=0.5)
    assert second.status == "optimal"


@pytest.mark.slow
def test_a_mip_after_a_long_mip_stops_at_its_own_limit() -> None:
    """HiGHS times a MIP by its own run, not by the session's clock: a limit that added the
    clock let each master run as long as all before it (529 s on a 35 s limit)."""
    options = PlannerOptions(mccormick_segments=1)
    model = build_model(build_problem(_scenario(), _carry(40), options)).model
    session = SolverSession(model)
    first = session.solve(time_limit=1.5, rel_gap=1e-9)
    assert first.status == "time_limit" and first.seconds >= 1.4  # the clock ended it
    corner = next(iter(model.px.values()))
    corner.setub(corner.ub - 1e-3)  # a changed model, so that HiGHS runs again
    second = session.solve(time_limit=0.2, rel_gap=1e-9)
    assert second.status == "time_limit"
    # 0.26 s against 2.07 s; with the clock added to its limit it ran 1.84 s
    assert second.seconds < 0.5 * first.seconds


@pytest.mark.slow
def test_a_mip_stops_at_its_deadline_by_its_interrupt_with_its_limit_after_it() -> None:
    """A MIP's deadline is an interrupt; its own time_limit, a backstop for a node LP that
    never returns to the callback, falls MIP_BACKSTOP later on HiGHS's added-up clock, so
    no part of the run reaches it first (vimiqp.solver.interrupt.time_limit_option)."""
    options = PlannerOptions(mccormick_segments=1)
    model = build_model(build_problem(_scenario(), _carry(40), options)).model
    session = SolverSession(model)
    stopped = session.solve(time_limit=0.3, rel_gap=1e-9)
    # The interrupt is polled between HiGHS's steps, so the run ends some way past 0.3 s:
    # 0.79 s quiet and 1.33 s loaded on a slow machine, where the run left alone is optimal
    # after 14.4 s. Against that run, not a number of seconds, so any machine speed passes.
    alone = SolverSession(build_model(build_problem(_scenario(), _carry(40), options)).model)
    full = alone.solve(time_limit=600.0, rel_gap=1e-9)
    assert full.status == "optimal"
    assert stopped.status == "time_limit" and 0.25 <= stopped.seconds < 0.25 * full.seconds
    highs = session._compiled.highs  # type: ignore[union-attr]
    # set before the run, so at most the run's own seconds less than the clock after it
    limit = highs.getOptionValue("time_limit")[1] - MIP_BACKSTOP
    assert highs.getRunTime() - stopped.seconds - 1e-3 <= limit - 0.3 <= highs.getRunTime()
    for v in model.component_data_objects(pyo.Var):
        if v.is_binary():
            v.domain = pyo.Reals
    assert session.solve(time_limit=5.0).status == "optimal"
    assert highs.getOptionValue("time_limit")[1] < math.inf


@pytest.mark.slow
@pytest.mark.usefixtures("python_sigint")
def test_ctrl_c_during_a_mip_ends_it_and_is_raised_after_it() -> None:
    """A signal's handler may not run inside HiGHS's interrupt callback (its exception was
    lost in HiGHS: "Solve error", and the plan went on): SIGINT is held, ends the run,
    and its KeyboardInterrupt is raised when the run returns."""
    options = PlannerOptions(mccormick_segments=1)
    model = build_model(build_problem(_scenario(), _carry(40), options)).model
    session = SolverSession(model)
    handler = signal.getsignal(signal.SIGINT)

    def press_ctrl_c_once_held() -> None:
        # Only once the run holds SIGINT: a fixed 0.3 s could fall before it on a loaded
        # machine (the model still compiling), where a KeyboardInterrupt can be lost
        while signal.getsignal(signal.SIGINT) is handler:
            time.sleep(0.01)
        time.sleep(0.3)
        os.kill(os.getpid(), signal.SIGINT)

    presser = threading.Thread(target=press_ctrl_c_once_held, daemon=True)
    start = time.perf_counter()
    presser.start()
    with pytest.raises(KeyboardInterrupt):
        session.solve(time_limit=30.0, rel_gap=1e-9)
    # the run was ended, not waited out: it takes 11-15 s alone
    assert time.perf_counter() - start < 5.0
    assert signal.getsignal(signal.SIGINT) is handler  # restored


@pytest.mark.slow
def test_warm_start_gives_a_short_solve_its_incumbent() -> None:
    """The outer approximation restores its best solution after other solves and offers
    it to the next master: HiGHS must start from it (cold, it finds none in 0.3 s)."""
    problem = build_problem(_scenario(), _carry(20), PlannerOptions(mccormick_segments=1))
    model = build_model(problem).model
    session = SolverSession(model)
    _pin_facets(model, (0, 2))  # pinched top and bottom: feasible
    assert session.solve(time_limit=5.0).has_solution
    best = {id(v): v.value for v in model.component_data_objects(pyo.Var)}
    _pin_facets(model, (1, 1))  # both fingers on one side: nothing holds it up
    assert session.solve(time_limit=5.0).status == "infeasible"
    for v in model.T.values():
        v.setlb(0.0)
        v.setub(1.0)
    for v in model.component_data_objects(pyo.Var):
        v.set_value(best[id(v)], skip_validation=True)
    started = session.solve(time_limit=0.3, warm_start=True)
    assert started.has_solution


def _square_handles(steps: int) -> ModelHandles:
    problem = build_problem(_scenario(), _carry(steps), PlannerOptions(mccormick_segments=1))
    return build_model(problem)


def _answers(model: pyo.ConcreteModel, solver: str) -> tuple[str, float | None]:
    outcome = SolverSession(model, solver).solve(time_limit=60.0, rel_gap=1e-9)
    return outcome.status, outcome.objective


@pytest.mark.slow
@pytest.mark.parametrize("pinned", [(0, 2), (1, 1)])
def test_compiled_highs_and_pyomos_highs_agree(pinned: tuple[int, int]) -> None:
    """The same facet-pinned MILP through the compiled session and through pyomo's HiGHS
    interface: the same status, and the same optimal objective."""
    model = _square_handles(6).model
    _pin_facets(model, pinned)
    compiled = _answers(model, "highs")
    through_pyomo = _answers(model, PYOMO_HIGHS)
    assert compiled[0] == through_pyomo[0]
    assert compiled[0] == ("optimal" if pinned == (0, 2) else "infeasible")
    if compiled[1] is not None:
        assert through_pyomo[1] == pytest.approx(compiled[1], rel=1e-6, abs=1e-9)


def _fresh(model: pyo.ConcreteModel) -> tuple[str, float | None]:
    """The answer of a session that compiles the model as it now stands."""
    return _answers(model, "highs")


def test_every_edit_reaches_highs_as_a_fresh_compile_would() -> None:
    """One session through a sequence of edits (pinned bounds, a quadratic objective and
    back, a constraint block off and on, added and deleted cuts and variables) answers
    each time as a session compiled from scratch at that point does."""
    handles = _square_handles(4)
    model = handles.model
    session = SolverSession(model)

    def same() -> None:
        outcome = session.solve(time_limit=60.0, rel_gap=1e-9)
        fresh = _fresh(model)
        assert outcome.status == fresh[0]
        if fresh[1] is not None:
            assert outcome.objective == pytest.approx(fresh[1], rel=1e-6, abs=1e-9)

    _pin_facets(model, (0, 2))
    same()
    for v in model.component_data_objects(pyo.Var):
        if v.is_binary():
            v.domain = pyo.Reals  # a QP needs continuous columns
    first = next(iter(model.px.values()))
    model.quadratic = pyo.Objective(expr=(first - 0.3) ** 2)
    next(o for o in model.component_objects(pyo.Objective) if o is not model.quadratic
         ).deactivate()
    same()
    handles.envelope.deactivate()
    same()
    handles.envelope.activate()
    model.fence = pyo.Constraint(expr=first <= pyo.value(first) - 0.01)
    same()
    model.fence.deactivate()  # the optimum moves back
    same()
    model.fence.activate()
    same()
    model.fence.deactivate()
    model.extra = pyo.Var(bounds=(0.0, 1.0))
    model.cut = pyo.Constraint(expr=first >= 0.31 + model.extra)
    same()
    model.extra.setlb(0.2)  # the cut then pushes the first finger coordinate to 0.51
    same()
    model.del_component(model.cut)
    model.del_component(model.extra)
    same()
    model.del_component(model.quadratic)
    next(iter(model.component_objects(pyo.Objective))).activate()
    same()
