"""vimiqp: hierarchical planning of object-contact trajectories (VI-MIQP) on open solvers.

The pipeline, one module per stage:

scenario -> geometry (C-free slices, convex regions) -> roadmap (graph, value iteration)
-> motion (sampled object motions) -> contact (mixed-integer contact optimisation,
solved through ``solver``) -> planner (forward search with backtracking) -> planfile
-> verify -> render; ``cli`` is the only place that prints or picks paths.
"""

from vimiqp.numerics import pin_kernels as _pin_kernels

_pin_kernels()  # before anything imports numpy: the same arithmetic on every machine

__version__ = "0.1.0"
