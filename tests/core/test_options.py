"""PlannerOptions validates every field on construction, with an OptionsError that names
the field, what was expected and what was found (issue #12: one source of options)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from vimiqp import options as options_module
from vimiqp.errors import OptionsError, VimiqpError
from vimiqp.options import PlannerOptions

# checked one by one
CHECKED_ELSEWHERE = {"slice_range", "solver", "successor_order", "envelope_encoding"}


def test_every_field_has_a_stated_range() -> None:
    """A new option cannot slip in unchecked: each field is in one of the range tables."""
    tables = (set(options_module.WHOLE_RANGES) | set(options_module.POSITIVE)
              | set(options_module.NON_NEGATIVE) | set(options_module.FLAGS) | CHECKED_ELSEWHERE)
    assert {f.name for f in dataclasses.fields(PlannerOptions)} == tables


@pytest.mark.parametrize(("name", "value"), [
    ("slices", 0), ("slices", 2.5), ("slices", True), ("max_samples", 10**6),
    ("mip_node_limit", 0), ("chunk_steps", 0), ("oa_iterations", -1),
    ("dt", 0.0), ("dt", math.nan), ("dt", 11.0), ("time_limit", math.inf),
    ("mip_gap", -1e-3), ("torque_tolerance", 0.0), ("torque_tolerance", 0.04),
    ("contact_tolerance", 2e-3), ("contact_snap", -1e-3),
    ("finger_radius", -1e-3), ("weight_force", math.nan), ("facet_margin", 0.5),
    ("exact_polish", 1), ("incremental", "yes"),
    ("solver", ""), ("successor_order", "best"), ("slice_range", (1.0, 0.0)),
    ("envelope_encoding", "bits"), ("arrival_regrasps", -1),
])
def test_a_bad_value_is_an_options_error_naming_the_field(name: str, value: object) -> None:
    with pytest.raises(OptionsError, match=rf"planner\.{name}: expected .* \(got ") as info:
        PlannerOptions(**{name: value})  # type: ignore[arg-type]
    assert isinstance(info.value, VimiqpError)


def test_probabilities_must_leave_room_for_vertices() -> None:
    with pytest.raises(OptionsError, match="p_inside/p_edge"):
        PlannerOptions(p_inside=0.7, p_edge=0.4)


def test_unknown_override_is_an_options_error() -> None:
    with pytest.raises(OptionsError, match="unknown planner options"):
        PlannerOptions().with_overrides(cto_time_limit=20.0)


def test_the_defaults_are_valid() -> None:
    assert PlannerOptions().mip_node_limit == 500
