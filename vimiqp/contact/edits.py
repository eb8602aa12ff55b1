"""Every change the solve loops make to a built contact model, as context managers.

Each manager states what it changes and restores it on exit, normal or by an exception,
so that no caller can leave the model changed: ``pinned`` (variable bounds, and domains),
``objective`` (the active objective), ``envelope_off`` (the McCormick envelope's
activation), ``temporary_cuts`` (added constraints), ``slack_variables`` (added
variables). The one lasting edit is ``keep_tangent_cuts``: outer-approximation cuts of
J's squares, valid for the whole model, which every later solve should keep.

Loaded values are the solution, not the model: ``snapshot`` and ``restore_values`` save
and put them back, and a solve without a solution leaves them as they were.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from contextlib import AbstractContextManager, contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np
import pyomo.environ as pyo
from pyomo.common.modeling import unique_component_name

from vimiqp.contact.handles import ModelHandles

Snapshot = dict[int, float | None]  # variable values by id(variable)


@contextmanager
def pinned(variables: Sequence[pyo.Var], lower: Sequence[float],
           upper: Sequence[float] | None = None, continuous: bool = False) -> Iterator[None]:
    """Bound each variable to [lower, upper] (pinned at ``lower`` without ``upper``).

    Through bounds, not ``Var.fix()``: the persistent solver then only changes column
    bounds, where fixing would make it rebuild every constraint that mentions them
    (measured: 2/3 of planning time). ``continuous`` makes the variables real first (a QP
    with integer columns is refused, even pinned ones). Restores: every variable's lower
    and upper bound and its domain."""
    domains = [(v, v.domain) for v in variables]
    bounds: list[tuple[pyo.Var, Any, Any]] = []
    try:
        for v in variables if continuous else ():
            v.domain = pyo.Reals
        # Read after the domain change: a binary's bounds then are its own (None if it
        # has none), not its domain's, so that putting them back changes nothing.
        bounds = [(v, v.lb, v.ub) for v in variables]
        for v, lo, hi in zip(variables, lower, lower if upper is None else upper, strict=True):
            v.setlb(lo)
            v.setub(hi)
        yield
    finally:
        for v, lb, ub in bounds:
            v.setlb(lb)
            v.setub(ub)
        for v, domain in domains:
            v.domain = domain


def pinned_here(variables: Sequence[pyo.Var], integral: bool = False
                ) -> AbstractContextManager[None]:
    """``pinned`` at the variables' loaded values; ``integral``: binaries, rounded and made
    continuous for the pin. Restores what ``pinned`` restores."""
    values = [float(pyo.value(v)) for v in variables]
    if integral:
        values = [float(round(x)) for x in values]
    return pinned(variables, values, continuous=integral)


@contextmanager
def objective(h: ModelHandles, goal: Any) -> Iterator[None]:
    """Minimise ``goal`` instead: an objective of the model, or an expression (minimised
    through a temporary Objective). Restores: the objectives that were active, and
    deletes the temporary one."""
    m = h.model
    active = list(m.component_objects(pyo.Objective, active=True))
    name = None
    try:
        for o in active:
            o.deactivate()
        if isinstance(goal, pyo.Objective):
            goal.activate()
        else:
            name = unique_component_name(m, "temporary_objective")
            m.add_component(name, pyo.Objective(expr=goal))
        yield
    finally:
        if name is not None and m.component(name) is not None:
            m.del_component(name)
        elif isinstance(goal, pyo.Objective):
            goal.deactivate()
        for o in active:
            o.activate()


@contextmanager
def envelope_off(h: ModelHandles) -> Iterator[None]:
    """Deactivate the McCormick envelope (CT2): for the exact product w = s g, which lets
    s leave its piece. Restores: the envelope's activation as it was."""
    was_active = h.envelope.active
    try:
        h.envelope.deactivate()
        yield
    finally:
        if was_active:
            h.envelope.activate()


@contextmanager
def temporary_cuts(h: ModelHandles, rows: Iterable[Any]) -> Iterator[pyo.ConstraintList]:
    """Add ``rows`` (relational expressions) as one constraint list. Restores: deletes it."""
    m = h.model
    name = unique_component_name(m, "temporary_cuts")
    cuts = pyo.ConstraintList()
    m.add_component(name, cuts)
    try:
        for row in rows:
            cuts.add(row)
        yield cuts
    finally:
        m.del_component(name)


@dataclass(frozen=True)
class Slacks:
    """Non-negative slacks of a linearised w = s g per (finger, step), N m: up and down."""

    up: pyo.Var
    down: pyo.Var

    def total(self) -> Any:
        """The sum of every slack (an expression)."""
        return sum(self.up[i] + self.down[i] for i in self.up)

    def value(self) -> float:
        """The sum of every slack at the loaded solution, N m."""
        return float(sum(pyo.value(self.up[i]) + pyo.value(self.down[i]) for i in self.up))


@contextmanager
def slack_variables(h: ModelHandles) -> Iterator[Slacks]:
    """Add the slacks of a linearised w = s g. Restores: deletes them (their constraints,
    added with ``temporary_cuts`` inside this block, are gone by then)."""
    m = h.model
    names = [unique_component_name(m, f"slack_{side}") for side in ("up", "down")]
    try:
        for name in names:
            m.add_component(name, pyo.Var(m.C, m.S, domain=pyo.NonNegativeReals))
        yield Slacks(m.component(names[0]), m.component(names[1]))
    finally:
        for name in names:
            if m.component(name) is not None:
                m.del_component(name)


def keep_tangent_cuts(h: ModelHandles, points: np.ndarray) -> None:
    """The lasting edit: tangent cuts eta_i >= 2 a x_i - a^2 z_i of J's squares at the
    points a, z_i the term's indicator (perspective cut, valid because x_i = 0 when
    z_i = 0), else 1. Valid for the whole model, so they stay."""
    cost = h.the_cost()
    for i, a in enumerate(points):
        if abs(a) > 1e-9:
            z = cost.indicator[i]
            cost.cuts.add(cost.eta[i] >= 2 * a * cost.q[i] - a * a * (1 if z is None else z))


def keep_tangent_cuts_here(h: ModelHandles) -> None:
    """``keep_tangent_cuts`` at the loaded solution."""
    cost = h.the_cost()
    keep_tangent_cuts(h, np.array([pyo.value(cost.q[i]) for i in h.model.Q]))


def snapshot(h: ModelHandles) -> Snapshot:
    """The loaded value of every variable (by id), to put back with ``restore_values``."""
    return {id(v): v.value for v in h.model.component_data_objects(pyo.Var)}


def restore_values(h: ModelHandles, values: Snapshot) -> None:
    """Load ``values`` back into every variable that is not fixed."""
    for v in h.model.component_data_objects(pyo.Var):
        if id(v) in values and not v.fixed:
            v.set_value(values[id(v)], skip_validation=True)
