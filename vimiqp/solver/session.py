"""The solver session: one model, one solver, a sequence of solves.

HiGHS (the default, ``"highs"``) gets the model compiled once into arrays
(``vimiqp.solver.compiled``); every later edit of the model reaches HiGHS as array calls.
Any other Pyomo MILP solver a user has installed (gurobi, cplex, scip, cbc, and
``highs-pyomo``: HiGHS through pyomo's own interface, for comparisons) works through
``pyo.SolverFactory``. Infeasible, a spent work budget, time-limit and a solver's own
"solve error" (it ran, and ended without a solution for a reason other than these) are
results (``SolveOutcome.status``); a missing or crashed solver raises ``SolverError``.

Work is bounded deterministically: a node limit per MILP solve (``node_limit``) and
HiGHS's QP iteration limit end a solve as ``work_limit`` (or ``feasible`` with what it
found) whatever the machine's speed. The time limit of a solve is only the time left to
the whole command; a solve it stops is ``time_limit``, which the search turns into a
timeout of the whole plan, never a rejected motion.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import highspy
import pyomo.environ as pyo
from pyomo.opt import TerminationCondition as LegacyTC

from vimiqp.errors import SolverError
from vimiqp.solver.compiled import CompiledHighs
from vimiqp.solver.interrupt import deadline_interrupt, time_limit_option

log = logging.getLogger(__name__)

Status = Literal["optimal", "feasible", "infeasible", "work_limit", "time_limit", "error"]

# Measured on the contact optimisation (docs/performance.md): a small cut pool keeps HiGHS
# from spending its time in root-node separation on these short-lived feasibility MILPs.
# HiGHS's active-set QP solver can cycle at a degenerate start (seen: 240,000 iterations
# in 10 s without moving, on a squeezing grasp); the limit (about 0.4 s) stops it at its
# feasible start, a valid if poor upper bound, where it would otherwise use the whole call.
HIGHS_OPTIONS: dict[str, Any] = {"mip_pool_soft_limit": 500, "threads": 1, "output_flag": False,
                                 "qp_iteration_limit": 10000, "random_seed": 0}
# A MILP solved with this relative gap or more only seeks a feasible point (a schedule).
# HiGHS's restarts (presolve again once enough integers are fixed at the root) do not
# pay there: without them the T unpeg's four slowest proofs took 24.3 s, not 36.6 s.
FEASIBILITY_GAP = 1.0
# pyomo's own HiGHS interface, through SolverFactory (``--solver highs-pyomo``)
PYOMO_HIGHS = "highs-pyomo"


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
        self._compiled: CompiledHighs | None = None  # HiGHS's copy, made at the first solve
        self._solver: Any = None
        if solver != "highs":
            self._solver = pyo.SolverFactory("highs" if solver == PYOMO_HIGHS else solver)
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
                outcome = self._solve_highs(time_limit, rel_gap, warm_start)
            else:
                outcome = self._solve_legacy(time_limit, rel_gap)
        except SolverError:
            raise
        except Exception as exc:  # a crashed solver is an error, not a result
            raise SolverError(f"{self.name} failed: {exc}") from exc
        seconds = time.perf_counter() - start
        return SolveOutcome(outcome[0], outcome[1], outcome[2], seconds, outcome[3])

    def _solve_highs(self, time_limit: float, rel_gap: float, warm_start: bool) -> _Ending:
        if self._compiled is None:
            self._compiled = CompiledHighs(self.model)
        compiled = self._compiled
        compiled.sync()
        highs = compiled.highs
        options = {**HIGHS_OPTIONS, "mip_max_nodes": self.node_limit, "mip_rel_gap": rel_gap,
                   "time_limit": time_limit_option(compiled, time_limit),
                   "mip_allow_restart": rel_gap < FEASIBILITY_GAP}
        for key, value in options.items():
            highs.setOptionValue(key, value)
        if warm_start:  # set just before the run: any model edit would discard it
            compiled.offer_start(compiled.columns)
        # The C++ run, without highspy's Python interrupt callbacks: a signal (Ctrl-C, a
        # batch worker's SIGTERM) is held while it lasts and handled when it returns, where
        # the CLI and the batch workers handle it (vimiqp.solver.interrupt).
        with deadline_interrupt(compiled, time.perf_counter() + time_limit):
            highs.run()
        return _highs_ending(compiled)

    def _solve_legacy(self, time_limit: float, rel_gap: float) -> _Ending:
        nodes = self.node_limit
        options = {"gurobi": {"TimeLimit": time_limit, "MIPGap": rel_gap, "NodeLimit": nodes,
                              "Threads": 1, "Seed": 0},
                   "cplex": {"timelimit": time_limit, "mipgap": rel_gap,
                             "mip_limits_nodes": nodes, "threads": 1},
                   "scip": {"limits/time": time_limit, "limits/gap": rel_gap,
                            "limits/nodes": nodes},
                   "cbc": {"sec": time_limit, "ratioGap": rel_gap, "maxNodes": nodes},
                   PYOMO_HIGHS: {**HIGHS_OPTIONS, "time_limit": time_limit,
                                 "mip_rel_gap": rel_gap, "mip_max_nodes": nodes},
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


def _highs_ending(compiled: CompiledHighs) -> _Ending:
    """The status, objective, bound and reason of HiGHS's last run; loads its solution into
    the model when it has one. (The mapping of pyomo's own HiGHS interface.)"""
    highs = compiled.highs
    status = highs.getModelStatus()
    info = highs.getInfo()
    has = info.primal_solution_status == 2  # 0 none, 1 infeasible, 2 feasible
    if has:
        compiled.load_solution()
    objective = _finite(info.objective_function_value) if has else None
    kind = highspy.HighsModelStatus
    if info.mip_node_count == -1:  # not a MIP: the bound is the LP/QP's optimum
        bound = objective if status == kind.kOptimal else None
    else:
        bound = _finite(info.mip_dual_bound)
    if status == kind.kOptimal and has:
        return "optimal", objective, bound, ""
    if status in (kind.kInfeasible, kind.kUnboundedOrInfeasible):
        return "infeasible", None, None, ""
    if status in (kind.kIterationLimit, kind.kSolutionLimit):  # node or QP iteration limit
        return ("feasible" if has else "work_limit"), objective, bound, ""
    if status in (kind.kTimeLimit, kind.kInterrupt):  # the clock ended it: nothing counts
        return "time_limit", objective, bound, ""
    if has:
        return "feasible", objective, bound, ""
    # HiGHS's "Solve error" (and any other ending without a solution): the caller
    # decides what to try next (cf. ERGO-Code/HiGHS#2973 for its active-set QP solver).
    return "error", None, None, f"highs ended with {highs.modelStatusToString(status)}"


def _objective(model: pyo.ConcreteModel) -> Any:
    return next(model.component_data_objects(pyo.Objective, active=True))


def _finite(value: Any) -> float | None:
    try:
        v = float(value)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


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
