"""vimiqp: hierarchical planning of object-contact trajectories (VI-MIQP) on open solvers.

The pipeline, one module per stage:

scenario -> geometry (C-free slices, convex regions) -> roadmap (graph, value iteration)
-> motion (sampled object motions) -> contact (mixed-integer contact optimisation,
solved through ``solver``) -> planner (forward search with backtracking) -> planfile
-> verify -> render; ``cli`` is the only place that prints or picks paths.
"""

__version__ = "0.1.0"
