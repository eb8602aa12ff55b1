"""The standard a contact call's answer must meet to be kept (vimiqp.search.exactness):
the torque balance within ``torque_tolerance`` (1e-6) of m g R and the force balance
within as much of m g, the two thresholds of ``vimiqp verify``'s rule 5. The square of
tests/scenes.py: 0.1 kg, so m g = 0.981 N."""

from __future__ import annotations

import pytest

from tests.scenes import square_scenario
from vimiqp.constants import GRAVITY
from vimiqp.contact import CtoResult
from vimiqp.search.exactness import exact_enough, torque_scale


def _result(torque: float | None, force: float | None) -> CtoResult:
    return CtoResult("feasible", None, torque_residual=torque, force_residual=force)


@pytest.mark.parametrize(("torque", "force", "kept"), [
    (0.0, 0.0, True),
    (0.9e-6, 0.9e-6, True),  # both just within (fractions of m g R and of m g)
    (2e-6, 0.0, False),  # the torque alone fails
    (0.0, 2e-6, False),  # the force alone fails: a light object's solver slack
    (None, 0.0, False),  # no residual known: not exact
    (0.0, None, False),
])
def test_both_balances_decide(torque: float | None, force: float | None, kept: bool) -> None:
    scenario = square_scenario()
    weight = scenario.object.mass * GRAVITY
    result = _result(None if torque is None else torque * torque_scale(scenario),
                     None if force is None else force * weight)
    assert exact_enough(scenario, scenario.planner, result) is kept
