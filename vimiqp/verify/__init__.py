"""The independent verifier of plan files (``vimiqp verify``): ``rules`` holds the physics
rules of the plan format, ``geometry`` its own small geometry. Nothing here imports the
planner's geometry or contact model, so a bug they share cannot pass unseen."""

from vimiqp.verify.rules import Verification, verify_plan

__all__ = ["Verification", "verify_plan"]
