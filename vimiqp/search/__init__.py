"""Search stage (paper Sec. IV): the forward pass with backtracking over the roadmap that
ties the levels together (``forward``), and the conversion of the object trajectory and its
contact solutions into a ``Plan`` (``trajectory``)."""

from vimiqp.search.forward import plan, plan_contacts

__all__ = ["plan", "plan_contacts"]
