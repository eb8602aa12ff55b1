"""A contact call runs with the garbage collector paused, and leaves it as it found it
(on, or off), also when the call raises."""

from __future__ import annotations

import gc

import pytest

import vimiqp.contact.optimise as optimise
from tests.scenes import lift, square_scenario
from vimiqp.contact import build_problem, solve_cto
from vimiqp.options import PlannerOptions


def _problem():  # type: ignore[no-untyped-def]
    return build_problem(square_scenario(), lift(6), PlannerOptions())


def test_the_collector_is_paused_in_a_call_and_back_on_after_it(
        monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[bool] = []
    build = optimise.build_model

    def recording(problem):  # type: ignore[no-untyped-def]
        seen.append(gc.isenabled())
        return build(problem)

    monkeypatch.setattr(optimise, "build_model", recording)
    assert gc.isenabled()
    result = solve_cto(_problem(), 60.0)
    assert result.status == "feasible"
    assert seen and not any(seen)
    assert gc.isenabled()


def test_a_call_that_raises_gives_the_collector_back(monkeypatch: pytest.MonkeyPatch) -> None:
    def failing(problem):  # type: ignore[no-untyped-def]
        raise RuntimeError("build failed")

    monkeypatch.setattr(optimise, "build_model", failing)
    with pytest.raises(RuntimeError):
        solve_cto(_problem(), 60.0)
    assert gc.isenabled()
    gc.disable()
    try:
        with pytest.raises(RuntimeError):
            solve_cto(_problem(), 60.0)
        assert not gc.isenabled()  # a caller's own pause is kept
    finally:
        gc.enable()
