"""Simulation stage: execute a plan open-loop in MuJoCo and measure how far the object
ends from its goal (``vimiqp simulate``, docs/simulation.md).

``simulate_plan(plan, options, max_force) -> Simulation`` is the entry point; ``model``
builds the MJCF from the plan file alone, ``schedule`` says what each finger is told to
do between knots, ``run`` steps MuJoCo, ``result`` holds the measurements and their
JSON, ``diagnose`` names the likely cause of a divergence. MuJoCo is imported only in
this package.
"""

from vimiqp.simulate.options import DEFAULT_MAX_FORCE, SimulationOptions
from vimiqp.simulate.result import FingerRecord, KnotRecord, Simulation
from vimiqp.simulate.run import simulate_plan

__all__ = ["DEFAULT_MAX_FORCE", "FingerRecord", "KnotRecord", "Simulation",
           "SimulationOptions", "simulate_plan"]
