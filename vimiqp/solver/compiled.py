"""A Pyomo model compiled once into one HiGHS instance, and kept in step by array edits.

The contact level writes its models in Pyomo and changes them between solves through the
scoped edits of ``vimiqp.contact.edits``: variable bounds and domains (pinned binaries),
the active objective, a constraint block's activation (the McCormick envelope), added
and deleted constraints (cuts) and variables (slacks). pyomo's persistent interface
re-reads the whole model on each of those solves; its ``set_instance`` alone took 0.44 s
of a 20-step contact call whose HiGHS runs took 0.06 s (docs/performance.md, issue #16).

``CompiledHighs`` compiles each constraint's linear representation once
(``vimiqp.solver.linear_terms``, or ``pyomo.repn`` for what that does not cover),
passes the whole model to HiGHS as column-wise arrays (``passModel``), and before each
run compares the model with what HiGHS holds and sends only the differences:

- columns: bounds (``changeColsBounds``) and integrality (``changeColsIntegrality``);
  variables added or deleted since (``addCols``, ``deleteCols``);
- rows: a deactivated constraint keeps its row, with free bounds (``changeRowsBounds``),
  and gets its bounds back when it is activated again; new constraints are compiled and
  added (``addRows``); deleted ones are deleted (``deleteRows``);
- the objective, when another one is active: costs (``changeColsCost``), offset, sense
  and Hessian (``passHessian``). A linear objective clears a Hessian that HiGHS holds, and
  leaves HiGHS alone when it holds none: passing an empty Hessian makes HiGHS drop its
  basis, and the next LP of these degenerate models then ends at another optimal vertex.

A fixed variable is a constant of the rows that mention it (as pyomo writes it); the
contact model fixes variables only while it is built. A model whose fixed set changes is
compiled again from scratch, which is correct, only slower.

Every model object that HiGHS holds is kept referenced here, so that ``id()`` of a deleted
constraint or variable cannot be reused by a new one while the old one is still mapped.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

import highspy
import numpy as np
import pyomo.environ as pyo
from pyomo.common.gc_manager import PauseGC
from pyomo.common.tee import capture_output
from pyomo.repn import generate_standard_repn

from vimiqp.errors import SolverError
from vimiqp.solver.linear_terms import linear_terms
from vimiqp.solver.model_walk import column_data, data_objects

INF = highspy.kHighsInf


class CompiledRow(NamedTuple):
    """One constraint as HiGHS holds it: lower <= sum(coefficient x[column]) <= upper.

    Kept only until HiGHS has it (then only its bounds are kept, to restore a freed row);
    a tuple, so that the garbage collector stops tracking it meanwhile."""

    columns: tuple[int, ...]
    coefficients: tuple[float, ...]
    lower: float
    upper: float


@dataclass(frozen=True)
class CompiledObjective:
    """A minimised objective: 0.5 x'Hx + cost'x + offset, H lower-triangular column-wise."""

    cost: dict[int, float]
    offset: float
    hessian: dict[tuple[int, int], float]  # (row, column), row >= column
    maximise: bool


def new_highs() -> highspy.Highs:
    """A silent HiGHS instance (its constructor writes a banner to the process's stdout)."""
    with capture_output(capture_fd=True):
        highs = highspy.Highs()
    highs.setOptionValue("output_flag", False)
    return highs


class CompiledHighs:
    """One Pyomo model held in one HiGHS instance (see the module docstring)."""

    def __init__(self, model: pyo.ConcreteModel) -> None:
        self.model = model
        self.highs = new_highs()
        # The compile makes many small objects that live as long as the model: with the
        # collector running, they set off a full collection of the whole heap (pyomo's
        # models) at about every call, 0.45 s each on the 20-step carry (measured).
        # pyomo's own compilers pause it for the same reason.
        with PauseGC():
            self._load()

    # --- the whole model, once -------------------------------------------------------

    def _load(self) -> None:
        variables = data_objects(self.model, pyo.Var)
        self._fixed = {id(v) for v in variables if v.fixed}
        # Columns in the order the rows first mention them, as pyomo's own interface
        # orders them (HiGHS's presolve and heuristics depend on the order; in declaration
        # order its runs on the 20-step carry took twice as long), then the variables no
        # row mentions.
        self._vars: list[Any] = []
        self._col: dict[int, int] = {}
        constraints = data_objects(self.model, pyo.Constraint, active=True)
        rows = [self._compile_row(c, new_columns=True) for c in constraints]
        for v in variables:
            if not v.fixed and id(v) not in self._col:
                self._col[id(v)] = len(self._vars)
                self._vars.append(v)
        lower, upper, integer = _column_data(self._vars)
        self._lower, self._upper, self._integer = lower, upper, integer
        self._cons: list[Any] = constraints
        self._row = {id(c): i for i, c in enumerate(constraints)}
        # Each row's own bounds, to restore a freed row: its coefficients live in HiGHS.
        self._bounds = [(r.lower, r.upper) for r in rows]
        self._freed: set[int] = set()  # rows of deactivated constraints (by id)
        start, index, coefficient = _column_wise(rows, len(self._vars))
        lp = highspy.HighsLp()
        lp.num_col_ = len(self._vars)
        lp.num_row_ = len(rows)
        lp.col_cost_ = np.zeros(len(self._vars))
        lp.col_lower_ = lower
        lp.col_upper_ = upper
        lp.row_lower_ = np.array([r.lower for r in rows], dtype=np.double)
        lp.row_upper_ = np.array([r.upper for r in rows], dtype=np.double)
        matrix = lp.a_matrix_  # a copy (pybind11): filled, then set back
        matrix.format_ = highspy.MatrixFormat.kColwise
        matrix.num_col_ = len(self._vars)
        matrix.num_row_ = len(rows)
        matrix.start_ = np.append(start, index.size).astype(np.int32)
        matrix.index_ = index
        matrix.value_ = coefficient
        lp.a_matrix_ = matrix
        lp.integrality_ = [highspy.HighsVarType(int(k)) for k in integer]
        self._check(self.highs.passModel(lp), "passModel")
        self._objective: Any = None
        # compiled objectives by id, each kept with its objective (so the id stays its own)
        self._objectives: dict[int, tuple[Any, CompiledObjective]] = {}
        self._has_hessian = False

    def _compile_row(self, constraint: Any, new_columns: bool = False) -> CompiledRow:
        """The row of ``constraint``; ``new_columns``: a variable not yet a column becomes
        the next one (while the model is loaded)."""
        low, body, high = constraint.to_bounded_expression(evaluate_bounds=True)
        variables, coefficients, constant = _linear_repn(constraint, body)
        terms: dict[int, float] = {}
        for v, a in zip(variables, coefficients, strict=True):
            if new_columns and id(v) not in self._col:
                self._col[id(v)] = len(self._vars)
                self._vars.append(v)
            column = self._col[id(v)]
            terms[column] = terms.get(column, 0.0) + float(a)
        constant = float(constant)
        lower = -INF if low is None else float(low) - constant
        upper = INF if high is None else float(high) - constant
        return CompiledRow(tuple(terms), tuple(terms.values()), lower, upper)

    # --- before each run: send what changed ----------------------------------------------

    def sync(self) -> None:
        """Bring HiGHS in step with the model as it now stands. Deleted rows go first, so
        that no row HiGHS keeps mentions a deleted column."""
        variables = data_objects(self.model, pyo.Var)
        if {id(v) for v in variables if v.fixed} != self._fixed:
            self.highs.clearModel()
            self._load()
            variables = data_objects(self.model, pyo.Var)
        active = data_objects(self.model, pyo.Constraint, active=True)
        active_ids = {id(c) for c in active}
        inactive = self._row.keys() - active_ids
        gone = {k for k in inactive if not _attached(self._cons[self._row[k]])}
        self._delete_rows(sorted(self._row[k] for k in gone))
        self._sync_columns([v for v in variables if not v.fixed])
        self._set_row_bounds(sorted(self._row[k] for k in inactive - gone - self._freed),
                             free=True)
        self._set_row_bounds(sorted(self._row[k] for k in self._freed & active_ids),
                             free=False)
        new = [c for c in active if id(c) not in self._row]
        if new:
            self._add_rows(new)
        self._sync_objective()

    def _sync_columns(self, variables: list[Any]) -> None:
        present = {id(v) for v in variables}
        gone = [j for j, v in enumerate(self._vars) if id(v) not in present]
        if gone:
            self._delete_columns(gone)
        new = [v for v in variables if id(v) not in self._col]
        if new:
            self._add_columns(new)
        lower, upper, integer = _column_data(self._vars)
        moved = np.flatnonzero((lower != self._lower) | (upper != self._upper)).astype(np.int32)
        if moved.size:
            self._check(self.highs.changeColsBounds(moved.size, moved, lower[moved],
                                                    upper[moved]), "changeColsBounds")
        switched = np.flatnonzero(integer != self._integer).astype(np.int32)
        if switched.size:
            self._check(self.highs.changeColsIntegrality(switched.size, switched,
                                                         integer[switched].astype(np.uint8)),
                        "changeColsIntegrality")
        self._lower, self._upper, self._integer = lower, upper, integer

    def _delete_columns(self, gone: list[int]) -> None:
        index = np.array(gone, dtype=np.int32)
        self._check(self.highs.deleteCols(index.size, index), "deleteCols")
        keep = np.ones(len(self._vars), dtype=bool)
        keep[index] = False
        self._vars = [v for v, k in zip(self._vars, keep, strict=True) if k]
        self._lower, self._upper = self._lower[keep], self._upper[keep]
        self._integer = self._integer[keep]
        self._col = {id(v): j for j, v in enumerate(self._vars)}
        self._objective = None  # costs were indexed by the old columns: sent again
        self._objectives = {}

    def _add_columns(self, new: list[Any]) -> None:
        lower, upper, integer = _column_data(new)
        zeros = np.zeros(len(new))
        self._check(self.highs.addCols(len(new), zeros, lower, upper, 0,
                                       np.zeros(len(new), dtype=np.int32),
                                       np.zeros(0, dtype=np.int32), np.zeros(0)), "addCols")
        first = len(self._vars)
        self._vars.extend(new)
        self._col.update({id(v): first + k for k, v in enumerate(new)})
        self._lower = np.concatenate([self._lower, lower])
        self._upper = np.concatenate([self._upper, upper])
        self._integer = np.concatenate([self._integer, np.zeros(len(new), dtype=np.int8)])

    def _set_row_bounds(self, rows: list[int], free: bool) -> None:
        if not rows:
            return
        index = np.array(rows, dtype=np.int32)
        lower = np.array([-INF if free else self._bounds[i][0] for i in rows])
        upper = np.array([INF if free else self._bounds[i][1] for i in rows])
        self._check(self.highs.changeRowsBounds(  # type: ignore[attr-defined] # not in the stub
            index.size, index, lower, upper),
                    "changeRowsBounds")
        for i in rows:
            (self._freed.add if free else self._freed.discard)(id(self._cons[i]))

    def _delete_rows(self, gone: list[int]) -> None:
        if not gone:
            return
        index = np.array(gone, dtype=np.int32)
        self._check(self.highs.deleteRows(index.size, index), "deleteRows")
        for i in gone:
            self._freed.discard(id(self._cons[i]))
        if gone[0] == len(self._cons) - len(gone):  # sorted, unique: the last rows
            # (temporary cuts, the usual case): no row moves
            for c in self._cons[gone[0]:]:
                del self._row[id(c)]
            del self._cons[gone[0]:], self._bounds[gone[0]:]
            return
        dropped = set(gone)
        self._cons = [c for i, c in enumerate(self._cons) if i not in dropped]
        self._bounds = [b for i, b in enumerate(self._bounds) if i not in dropped]
        self._row = {id(c): i for i, c in enumerate(self._cons)}

    def _add_rows(self, new: list[Any]) -> None:
        rows = [self._compile_row(c) for c in new]
        start = np.cumsum([0] + [len(r.columns) for r in rows[:-1]]).astype(np.int32)
        index = np.array([j for r in rows for j in r.columns], dtype=np.int32)
        value = np.array([a for r in rows for a in r.coefficients], dtype=np.double)
        self._check(self.highs.addRows(len(rows), np.array([r.lower for r in rows]),
                                       np.array([r.upper for r in rows]), index.size,
                                       start, index, value), "addRows")
        first = len(self._cons)
        self._cons.extend(new)
        self._bounds.extend((r.lower, r.upper) for r in rows)
        self._row.update({id(c): first + k for k, c in enumerate(new)})

    def _sync_objective(self) -> None:
        active = list(self.model.component_data_objects(pyo.Objective, active=True))
        if len(active) > 1:
            raise SolverError(f"the model has {len(active)} active objectives")
        goal = active[0] if active else None
        if goal is self._objective:
            return
        compiled = self._objectives.get(id(goal), (None, None))[1]
        if compiled is None:
            compiled = self._compile_objective(goal)
            self._objectives = {k: (o, c) for k, (o, c) in self._objectives.items()
                                if o is not None and _attached(o)}
            self._objectives[id(goal)] = (goal, compiled)
        n = len(self._vars)
        cost = np.zeros(n)
        for j, a in compiled.cost.items():
            cost[j] = a
        every = np.arange(n, dtype=np.int32)
        self._check(self.highs.changeColsCost(n, every, cost), "changeColsCost")
        self._check(self.highs.changeObjectiveOffset(compiled.offset), "changeObjectiveOffset")
        sense = highspy.ObjSense.kMaximize if compiled.maximise else highspy.ObjSense.kMinimize
        self._check(self.highs.changeObjectiveSense(sense), "changeObjectiveSense")
        if compiled.hessian or self._has_hessian:
            self._pass_hessian(compiled.hessian)
        self._objective = goal

    def _compile_objective(self, goal: Any) -> CompiledObjective:
        if goal is None:
            return CompiledObjective({}, 0.0, {}, False)
        repn = generate_standard_repn(goal.expr, quadratic=True)
        if repn.nonlinear_expr is not None:
            raise SolverError(f"objective {goal.name} is neither linear nor quadratic")
        cost: dict[int, float] = {}
        for v, a in zip(repn.linear_vars, repn.linear_coefs, strict=True):
            cost[self._col[id(v)]] = cost.get(self._col[id(v)], 0.0) + float(a)
        hessian: dict[tuple[int, int], float] = {}
        for (u, w), a in zip(repn.quadratic_vars, repn.quadratic_coefs, strict=True):
            i, j = self._col[id(u)], self._col[id(w)]
            key = (max(i, j), min(i, j))
            # HiGHS minimises 0.5 x'Hx: a x_i^2 is H_ii = 2a, a x_i x_j is H_ij = H_ji = a.
            hessian[key] = hessian.get(key, 0.0) + float(a) * (2.0 if i == j else 1.0)
        return CompiledObjective(cost, float(repn.constant), hessian,
                                 goal.sense == pyo.maximize)

    def _pass_hessian(self, hessian: dict[tuple[int, int], float]) -> None:
        n = len(self._vars)
        by_column = sorted(hessian.items(), key=lambda item: (item[0][1], item[0][0]))
        counts = np.bincount([j for (_, j), _ in by_column], minlength=n)
        start = np.concatenate([[0], np.cumsum(counts)[:-1]]).astype(np.int32)
        index = np.array([i for (i, _), _ in by_column], dtype=np.int32)
        value = np.array([a for _, a in by_column], dtype=np.double)
        self._check(self.highs.passHessian(n, index.size, int(highspy.HessianFormat.kTriangular),
                                           start, index, value), "passHessian")
        self._has_hessian = bool(hessian)

    # --- a run's inputs and outputs ---------------------------------------------------------

    def offer_start(self, variables: Iterable[Any]) -> None:
        """Set the loaded values of ``variables`` as HiGHS's starting solution (MIP start)."""
        pairs = [(self._col[id(v)], float(v.value)) for v in variables
                 if id(v) in self._col and v.value is not None]
        index = np.array([j for j, _ in pairs], dtype=np.int32)
        value = np.array([x for _, x in pairs], dtype=np.double)
        self._check(self.highs.setSolution(index.size, index, value), "setSolution")

    def load_solution(self) -> None:
        """Put HiGHS's primal solution into the model's variables."""
        values = self.highs.getSolution().col_value
        for v, x in zip(self._vars, values, strict=True):
            v.set_value(float(x), skip_validation=True)

    @property
    def has_integers(self) -> bool:
        """Whether HiGHS holds integer columns (it then solves a MIP), after ``sync``."""
        return bool(self._integer.any())

    @property
    def columns(self) -> Sequence[Any]:
        """The model's variables in HiGHS's column order."""
        return self._vars

    @staticmethod
    def _check(status: Any, call: str) -> None:
        if status == highspy.HighsStatus.kError:
            raise SolverError(f"HiGHS refused {call}")


def _linear_repn(constraint: Any, body: Any) -> tuple[Sequence[Any], Sequence[Any], Any]:
    """(variables, coefficients, constant) of a constraint's body: ``linear_terms``,
    or pyomo's repn for the expressions it does not cover."""
    fast = linear_terms(body)
    if fast is not None:
        return fast
    repn = generate_standard_repn(body, quadratic=False)
    if repn.nonlinear_expr is not None or repn.quadratic_vars:
        raise SolverError(f"constraint {constraint.name} is not linear")
    return repn.linear_vars, repn.linear_coefs, repn.constant


def _column_data(variables: Sequence[Any]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lower and upper bounds (HiGHS's infinity for none) and integrality (1 integer)."""
    return column_data(variables, INF)


def _column_wise(rows: Sequence[CompiledRow], n: int
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The rows' matrix in HiGHS's column-wise (CSC) arrays."""
    row_of = np.array([i for i, r in enumerate(rows) for _ in r.columns], dtype=np.int32)
    column = np.array([j for r in rows for j in r.columns], dtype=np.int32)
    value = np.array([a for r in rows for a in r.coefficients], dtype=np.double)
    order = np.lexsort((row_of, column))
    start = np.concatenate([[0], np.cumsum(np.bincount(column, minlength=n))[:-1]])
    return start.astype(np.int32), row_of[order], value[order]


def _attached(data: Any) -> bool:
    """Whether a constraint's or objective's data still belongs to a model (its component
    is deleted, perhaps garbage-collected, otherwise)."""
    owner = data.parent_component()
    return owner is not None and owner.parent_block() is not None
