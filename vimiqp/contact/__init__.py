"""The contact level (paper Sec. IV-C): the mixed-integer contact-trajectory optimisation.

``build_problem`` gathers what the sampled trajectory fixes, ``build_model`` writes
the Pyomo model (and names its parts in ``ModelHandles``), ``solve_cto`` solves it
through ``vimiqp.solver`` and decodes it.
"""

from vimiqp.contact.bound import BlockBound, block_lower_bound
from vimiqp.contact.decode import ContactSolution, decode, residuals
from vimiqp.contact.handles import ModelHandles
from vimiqp.contact.model import build_model
from vimiqp.contact.optimise import CtoResult, solve_cto
from vimiqp.contact.problem import CtoProblem, FingerBoundary, build_problem

__all__ = ["BlockBound", "ContactSolution", "CtoProblem", "CtoResult", "FingerBoundary",
           "ModelHandles", "block_lower_bound", "build_model", "build_problem", "decode",
           "residuals", "solve_cto"]
