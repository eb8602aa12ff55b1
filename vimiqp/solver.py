"""The solver adapter: the only module that talks to a solver.

HiGHS is used through Pyomo's persistent interface (``pyomo.contrib.solver``), so
that an outer-approximation loop can add cuts, fix binaries and swap objectives
without rebuilding. Any other Pyomo MILP solver a user has installed (gurobi,
cplex, scip, cbc, ...) works through ``pyo.SolverFactory``. Infeasible, a spent work
budget, time-limit and a solver's own "solve error" (it ran, and ended without a solution
for a reason other than these) are results (``SolveOutcome.status``); a missing or crashed
solver raises ``SolverError``.

Work is bounded deterministically: a node limit per MILP solve (``node_limit``) and
HiGHS's QP iteration limit end a solve as ``work_limit`` (or ``feasible`` with what it
found) whatever the machine's speed. The time limit of a solve is only the time left to
the whole command; a solve it stops is ``time_limit``, which the search turns into a
timeout of the whole plan, never a rejected motion.
"""

from __future__ import annotations

import functools
import logging
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pyomo.environ as pyo
from pyomo.opt import TerminationCondition as LegacyTC

from vimiqp.errors import SolverError

log = logging.getLogger(__name__)

Status = Literal["optimal", "feasible", "infeasible", "work_limit", "time_limit", "error"]

# Measured on the contact optimisation (docs/performance.md): a small cut pool keeps HiGHS
# from spending its time in root-node separation on these short-lived feasibility MILPs.
# HiGHS's active-set QP solver can cycle at a degenerate start (seen: 240,000 iterations
# in 10 s without moving, on a squeezing grasp); the limit (about 0.4 s) stops it at its
# feasible start, a valid if poor upper bound, where it would otherwise use the whole call.
HIGHS_OPTIONS: dict[str, Any] = {"mip_pool_soft_limit": 500, "threads": 1, "output_flag": False,
                                 "qp_iteration_limit": 10000, "random_seed": 0}


_Ending = tuple[Status, float | None, float | None, str]  # status, objective, bound, reason


@dataclass(frozen=True)
class SolveOutcome:
    """How one solve ended. ``bound`` is the proven bound on the objective (minimising);
    ``reason`` names the solver's termination when the status is "error"."""

    status: Status
    objective: float | None
    bound: float | None
    seconds: float
    reason: str = ""

    @property
    def has_solution(self) -> bool:
        return self.status in ("optimal", "feasible")


class SolverSession:
    """One solver attached to one model for a sequence of solves."""

    def __init__(self, model: pyo.ConcreteModel, solver: str = "highs",
                 node_limit: int = 500) -> None:
        self.model = model
        self.name = solver
        self.node_limit = node_limit  # branch-and-bound nodes per MILP solve
        self.tee = False
        if solver == "highs":
            self._solver = _highs()
        else:
            self._solver = pyo.SolverFactory(solver)
            if self._solver is None or not self._solver.available(exception_flag=False):
                raise SolverError(f"solver {solver!r} is not installed or not licensed "
                                  f"(install it, or use --solver highs: pip install highspy)")

    def solve(self, time_limit: float, rel_gap: float = 1e-4,
              warm_start: bool = False) -> SolveOutcome:
        """Solve the model as it now stands; load the solution into it if there is one.

        ``warm_start``: offer the values now in the model's variables as a first
        incumbent (HiGHS only; others ignore it)."""
        time_limit = max(time_limit, 0.01)
        start = time.perf_counter()
        try:
            if self.name == "highs":
                if warm_start:
                    self._offer_start()
                outcome = self._solve_highs(time_limit, rel_gap)
            else:
                outcome = self._solve_legacy(time_limit, rel_gap)
        except SolverError:
            raise
        except Exception as exc:  # a crashed solver is an error, not a result
            raise SolverError(f"{self.name} failed: {exc}") from exc
        seconds = time.perf_counter() - start
        return SolveOutcome(outcome[0], outcome[1], outcome[2], seconds, outcome[3])

    def _solve_highs(self, time_limit: float, rel_gap: float) -> _Ending:
        from pyomo.contrib.solver.common.results import SolutionStatus, TerminationCondition

        # HiGHS compares time_limit with its run clock, which adds up over every run of
        # one Highs object: after a long master, the next LP would stop at once.
        highs = getattr(self._solver, "_solver_model", None)
        spent = float(highs.getRunTime()) if highs is not None else 0.0
        res = self._solver.solve(self.model, time_limit=time_limit + spent, rel_gap=rel_gap,
                                 load_solutions=False,
                                 raise_exception_on_nonoptimal_result=False,
                                 solver_options=self._highs_options(), tee=self.tee)
        tc = res.termination_condition
        has = res.solution_status in (SolutionStatus.feasible, SolutionStatus.optimal)
        if has:
            res.solution_loader.load_vars()
        bound = _finite(res.objective_bound)
        objective = _finite(res.incumbent_objective)
        if tc == TerminationCondition.convergenceCriteriaSatisfied and has:
            return "optimal", objective, bound, ""
        if tc in (TerminationCondition.provenInfeasible,
                  TerminationCondition.infeasibleOrUnbounded):
            return "infeasible", None, None, ""
        if tc == TerminationCondition.iterationLimit:  # node or QP iteration limit
            return ("feasible" if has else "work_limit"), objective, bound, ""
        if tc in (TerminationCondition.maxTimeLimit, TerminationCondition.interrupted):
            return ("feasible" if has else "time_limit"), objective, bound, ""
        if has:
            return "feasible", objective, bound, ""
        # HiGHS's "Solve error" (and any other ending without a solution): the caller
        # decides what to try next (cf. ERGO-Code/HiGHS#2973 for its active-set QP solver).
        return "error", None, None, f"highs ended with {tc.name}"

    def _highs_options(self) -> dict[str, Any]:
        return {**HIGHS_OPTIONS, "mip_max_nodes": self.node_limit}

    def _offer_start(self) -> None:
        """Hand the model's values to HiGHS as a MIP start at its next run."""
        self._solver.start_from = self.model

    def _solve_legacy(self, time_limit: float, rel_gap: float) -> _Ending:
        nodes = self.node_limit
        options = {"gurobi": {"TimeLimit": time_limit, "MIPGap": rel_gap, "NodeLimit": nodes,
                              "Threads": 1, "Seed": 0},
                   "cplex": {"timelimit": time_limit, "mipgap": rel_gap,
                             "mip_limits_nodes": nodes, "threads": 1},
                   "scip": {"limits/time": time_limit, "limits/gap": rel_gap,
                            "limits/nodes": nodes},
                   "cbc": {"sec": time_limit, "ratioGap": rel_gap, "maxNodes": nodes}
                   }.get(self.name, {})
        res = self._solver.solve(self.model, options=options, load_solutions=False)
        tc = res.solver.termination_condition
        if tc in (LegacyTC.infeasible, LegacyTC.infeasibleOrUnbounded):
            return "infeasible", None, None, ""
        has = len(res.solution) > 0
        if has:
            self.model.solutions.load_from(res)
        obj = _finite(pyo.value(_objective(self.model))) if has else None
        bound = _finite(getattr(res.problem, "lower_bound", None))
        if tc == LegacyTC.optimal:
            return "optimal", obj, bound if bound is not None else obj, ""
        if tc in (LegacyTC.maxIterations, LegacyTC.maxEvaluations):
            return ("feasible" if has else "work_limit"), obj, bound, ""
        if tc == LegacyTC.maxTimeLimit:
            return ("feasible" if has else "time_limit"), obj, bound, ""
        if has:
            return "feasible", obj, bound, ""
        return "error", None, None, f"{self.name} ended with {tc}"


def _objective(model: pyo.ConcreteModel) -> Any:
    return next(model.component_data_objects(pyo.Objective, active=True))


def _finite(value: Any) -> float | None:
    try:
        v = float(value)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _highs() -> Any:
    solver = _highs_with_start()()
    if not solver.available():
        raise SolverError("HiGHS is not installed: pip install highspy")
    return solver


@functools.cache
def _highs_with_start() -> type:
    """pyomo's persistent HiGHS, subclassed once per process so that it can pass a MIP
    start just before HiGHS runs: a start set earlier is discarded by pyomo's own model
    update (its objective is re-sent on every solve), as measured: no incumbent after
    5 s with the start."""
    try:
        from pyomo.contrib.solver.solvers.highs import Highs
    except ImportError as exc:  # pragma: no cover - depends on the pyomo version
        raise SolverError(f"pyomo has no HiGHS interface ({exc}); "
                          "pip install 'pyomo>=6.9'") from exc

    class HighsWithStart(Highs):
        start_from: pyo.ConcreteModel | None = None

        def _solve(self) -> Any:
            _without_interrupt_callbacks(self._solver_model)
            if self.start_from is not None:
                columns = self._pyomo_var_to_solver_var_map
                pairs = [(columns[id(v)], float(v.value))
                         for v in self.start_from.component_data_objects(pyo.Var)
                         if id(v) in columns and v.value is not None]
                index = np.array([i for i, _ in pairs], dtype=np.int32)
                value = np.array([x for _, x in pairs])
                self._solver_model.setSolution(len(pairs), index, value)
                self.start_from = None
            return super()._solve()

        def _set_objective(self, obj: Any) -> None:
            # A linear objective must leave HiGHS with no Hessian, and with its basis:
            # - pyomo 6.10 passes a Hessian only for quadratic terms, so after a QP the
            #   next MILP master would silently keep the old squares: cleared here;
            # - pyomo 6.11 passes an empty Hessian with every linear objective, and HiGHS
            #   then drops its basis, so the next LP is presolved cold and ends at another
            #   optimal vertex of these degenerate LPs (the corridor: 26 contact calls
            #   instead of 15; docs/performance.md): skipped when HiGHS holds none.
            highs = self._solver_model
            if highs is None or (obj is not None and obj.expr.polynomial_degree() not in (0, 1)):
                return super()._set_objective(obj)
            if highs.getHessianNumNz():
                super()._set_objective(obj)
                return _clear_hessian(highs)
            highs.passHessian = _ignore
            try:
                return super()._set_objective(obj)
            finally:
                del highs.passHessian

    return HighsWithStart


def _without_interrupt_callbacks(highs: Any) -> None:
    """Keep HiGHS from running Python callbacks during a solve.

    pyomo sets highspy's ``HandleKeyboardInterrupt`` just before each run, which registers
    Python interrupt callbacks; a signal's exception (Ctrl-C's KeyboardInterrupt, a batch
    worker's SIGTERM) is then raised inside a callback, printed as a bare traceback and
    swallowed, and the solve ends as an error: the plan went on after Ctrl-C. Without the
    callbacks the exception is raised when the solve returns (a solve is bounded by its
    work limits), where the CLI and the batch workers handle it."""
    cls: type = _highs_without_interrupts(type(highs))  # type: ignore[arg-type]
    if type(highs) is not cls:
        highs.HandleKeyboardInterrupt = False
        highs.__class__ = cls


@functools.cache
def _highs_without_interrupts(base: Any) -> type:
    """``base`` (highspy's Highs) with ``HandleKeyboardInterrupt`` pinned to False."""
    if getattr(base, "_vimiqp_no_interrupts", False):
        return base

    class HighsWithoutInterrupts(base):
        _vimiqp_no_interrupts = True

        @property
        def HandleKeyboardInterrupt(self) -> bool:  # noqa: N802 - highspy's name
            return False

        @HandleKeyboardInterrupt.setter
        def HandleKeyboardInterrupt(self, value: bool) -> None:  # noqa: N802
            """Ignored: see ``_without_interrupt_callbacks``."""

    return HighsWithoutInterrupts


def _clear_hessian(highs: Any) -> None:
    """Remove HiGHS's Hessian (a no-op when it has none)."""
    if highs.getHessianNumNz():
        import highspy  # present whenever a HiGHS model exists

        dim = highs.getNumCol()
        highs.passHessian(dim, 0, highspy.HessianFormat.kTriangular,
                          np.zeros(dim, dtype=np.int32), np.zeros(0, dtype=np.int32),
                          np.zeros(0, dtype=np.double))


def _ignore(*args: Any) -> None:
    """Stands in for a call that must not reach the solver."""


def write_model(model: pyo.ConcreteModel, path: str | Path) -> Path:
    """Write the model to an LP or MPS file (by suffix) for inspection."""
    path = Path(path)
    fmt = "mps" if path.suffix.lower() == ".mps" else "lp"
    model.write(str(path), format=fmt, io_options={"symbolic_solver_labels": True})
    return path


def model_size(model: pyo.ConcreteModel) -> dict[str, int]:
    """Counts of free variables, binaries and constraints of a model."""
    variables = binaries = 0
    for v in model.component_data_objects(pyo.Var, active=True):
        if v.fixed:
            continue
        variables += 1
        binaries += int(v.is_binary())
    constraints = sum(1 for _ in model.component_data_objects(pyo.Constraint, active=True))
    return {"variables": variables, "binaries": binaries, "constraints": constraints}
