"""The solver adapter: the only package that talks to a solver.

``session`` holds ``SolverSession`` (one model, one solver, a sequence of solves) and how
a solve ended (``SolveOutcome``); ``compiled`` holds HiGHS's copy of a Pyomo model, kept
in step with it by array edits.
"""

from vimiqp.solver.session import (
    HIGHS_OPTIONS,
    PYOMO_HIGHS,
    SolveOutcome,
    SolverSession,
    Status,
    model_size,
    write_model,
)

__all__ = ["HIGHS_OPTIONS", "PYOMO_HIGHS", "SolveOutcome", "SolverSession", "Status",
           "model_size", "write_model"]
