"""Reading a Pyomo model quickly: what ``CompiledHighs.sync`` reads before every run.

``sync`` compares the whole model with what HiGHS holds, before each of a contact call's
runs (about 600 in the corridor's plan). With pyomo's own accessors that took 13.6 ms a
sync on a 30-step corridor model (4002 columns, 9650 rows): per item, the generators of
``component_data_objects`` (3-4 us) and ``VarData.bounds`` and ``is_integer`` (about
6 us a variable). These read the same facts with fewer Python calls and give the same
answers, in the same order (tests/core/test_model_walk.py compares them on built models).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from pyomo.common.numeric_types import native_numeric_types


def data_objects(model: Any, ctype: Any, active: bool | None = None) -> list[Any]:
    """``list(model.component_data_objects(ctype, active=active))``: every data object of
    ``ctype`` in ``model`` and its (active) sub-blocks, in pyomo's order.

    Without pyomo's de-duplication, which only matters for ``Reference`` components: a
    model that has one is read by pyomo's accessor instead."""
    found: list[Any] = []
    for block in model.block_data_objects(active=active):
        for component in block.component_map(ctype, active=active).values():
            if component.is_reference():
                return list(model.component_data_objects(ctype, active=active))
            if component.is_indexed():
                values: Any = component.values()
            elif hasattr(component, "_data"):  # a scalar component, perhaps empty
                values = component._data.values()
            else:
                values = (component,)
            if active is None:
                found.extend(values)
            else:
                found.extend(d for d in values if d.active == active)
    return found


def column_data(variables: Sequence[Any], infinity: float
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lower and upper bounds of ``variables`` (``infinity`` for none, signed) and their
    integrality (1 integer), as ``VarData.bounds`` and ``is_integer`` give them.

    A domain's bounds and integrality are read once per domain; a variable's own bound
    is used as it is when it is a finite number (``pinned`` sets floats), and anything
    else (a parameter, an expression, an infinite bound) goes through ``bounds``."""
    n = len(variables)
    lower = np.empty(n)
    upper = np.empty(n)
    integer = np.zeros(n, dtype=np.int8)
    domains: dict[int, tuple[Any, Any, bool]] = {}
    for j, v in enumerate(variables):
        domain = v.domain
        known = domains.get(id(domain))
        if known is None:
            domain_lb, domain_ub = domain.bounds()
            known = domains[id(domain)] = (domain_lb, domain_ub, v.is_integer())
        lb, ub = v._lb, v._ub
        if _plain(lb) and _plain(ub):
            lb = known[0] if lb is None else lb if known[0] is None else max(lb, known[0])
            ub = known[1] if ub is None else ub if known[1] is None else min(ub, known[1])
        else:
            lb, ub = v.bounds
        lower[j] = -infinity if lb is None or lb == -math.inf else lb
        upper[j] = infinity if ub is None or ub == math.inf else ub
        integer[j] = 1 if known[2] else 0
    return lower, upper, integer


def _plain(bound: Any) -> bool:
    """None, or a finite number: a bound ``VarData.bounds`` would return as it is."""
    return bound is None or (bound.__class__ in native_numeric_types and math.isfinite(bound))
