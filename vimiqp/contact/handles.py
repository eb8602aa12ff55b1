"""Named handles on a built contact model: the groups of it that the solve loops edit or read.

``build_model`` returns a ``ModelHandles``; the solve loops (``vimiqp.contact.optimise``,
``vimiqp.contact.polish``) reach the model's parts through it, and change the model only
through ``vimiqp.contact.edits``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import pyomo.environ as pyo


@dataclass(frozen=True)
class CostHandles:
    """The cost J of the final call (Sec. IV-C): J = sum_i weight_i q_i^2 - margin_term.

    ``q`` are the squared terms' linear expressions (finger forces in N, accelerations in
    m/s^2), ``eta`` their epigraph variables (eta_i >= q_i^2 through tangent cuts held in
    ``cuts``), ``indicator`` the binary that is zero when a term is (None if there is none)."""

    q: pyo.Var
    eta: pyo.Var
    weight: dict[int, float]
    indicator: dict[int, Any]
    margin_term: pyo.Expression
    cuts: pyo.ConstraintList


@dataclass(frozen=True)
class ModelHandles:
    """One contact model and its variable and constraint groups (world frame, SI units).

    ``contact_point`` is s[c, t] (0..1 along the facet), ``normal_force`` fn[c, f, t] (N),
    ``facet_binary`` T[c, f, t], ``envelope_product`` wk[c, t, k] (the McCormick pieces
    of w = s g, N m), ``envelope`` the McCormick constraints (CT2), ``objective`` the
    model's own objective (J's epigraph form, or zero for feasibility)."""

    model: pyo.ConcreteModel
    contact_point: pyo.Var
    normal_force: pyo.Var
    facet_binary: pyo.Var
    envelope_product: pyo.Var
    envelope: pyo.ConstraintList
    objective: pyo.Objective
    cost: CostHandles | None

    @classmethod
    def of(cls, m: pyo.ConcreteModel) -> ModelHandles:
        """The handles of a model written by ``vimiqp.contact.model.build_model``."""
        cost = CostHandles(m.q, m.eta, m.q_weight, m.q_indicator, m.margin_term, m.cuts) \
            if hasattr(m, "q") else None
        return cls(m, m.s, m.fn, m.T, m.wk, m.env, m.objective, cost)

    def free_binaries(self) -> list[pyo.Var]:
        """Every binary of the model that is not fixed (facets, pieces, free-space regions)."""
        return [v for v in self.model.component_data_objects(pyo.Var)
                if v.is_binary() and not v.fixed]

    def the_cost(self) -> CostHandles:
        """The cost's handles; only a model built with the cost has them."""
        assert self.cost is not None, "the model was built without the cost J"
        return self.cost
