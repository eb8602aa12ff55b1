"""A plan into MuJoCo and its files: what ``vimiqp simulate`` and ``--simulate`` share.

``simulate_to_folder`` runs the simulation, writes ``simulation.json`` atomically and, if
asked, draws ``simulation.gif`` (the simulated object over the planned one). The finger
force limit comes from, in this order: the scenario (``fingers.max_force``), the plan
file's ``fingers.max_force``, the default of 10 N. Nothing here prints.
"""

from __future__ import annotations

from pathlib import Path

from vimiqp.fileio import write_json_atomic
from vimiqp.planfile import Plan
from vimiqp.scenario import Scenario
from vimiqp.simulate.options import DEFAULT_MAX_FORCE, SimulationOptions
from vimiqp.simulate.result import Simulation

__all__ = ["SIMULATION_FILES", "finger_limit", "simulate_to_folder"]

SIMULATION_FILES = ("simulation.json", "simulation.gif")


def finger_limit(plan: Plan, scenario: Scenario | None) -> tuple[float, str]:
    """The finger force limit (N) to simulate with, and where it came from."""
    if scenario is not None:
        return scenario.fingers.max_force, "scenario"
    if plan.finger_max_force is not None:
        return plan.finger_max_force, "plan"
    return DEFAULT_MAX_FORCE, "default"


def simulate_to_folder(plan: Plan, options: SimulationOptions, folder: Path, render: bool,
                       scenario: Scenario | None = None) -> Simulation:
    """Simulate ``plan``; write ``folder/simulation.json`` and, if ``render``,
    ``folder/simulation.gif`` (both atomically)."""
    from vimiqp.simulate.run import simulate_plan  # MuJoCo loads only when simulating

    max_force, source = finger_limit(plan, scenario)
    simulation = simulate_plan(plan, options, max_force, source)
    write_json_atomic(simulation.as_dict(), folder / "simulation.json")
    if render:
        from vimiqp.render.simulation import draw_simulation  # matplotlib only when drawing

        draw_simulation(plan, simulation, folder / "simulation.gif")
    return simulation
