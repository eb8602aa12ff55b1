"""Generated tasks as scenario files (``vimiqp.scenario/1``, docs/scenario-format.md) and the
README.md that lists them; every file goes through ``vimiqp.fileio``'s atomic writer.

The text is made here, not by a YAML library, so that the files are stable byte for byte:
numbers are written with ``repr`` of floats already rounded by the generator (vertices to
1e-7 m, world coordinates to 1 mm, poses to 1e-6 m and 1e-6 degrees).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from vimiqp.fileio import write_text_atomic
from vimiqp.suite.classes import CLASSES, GeneratedTask

__all__ = ["README", "scenario_text", "suite_readme", "write_suite"]

README = "README.md"


def _number(value: float) -> str:
    text = repr(float(value) + 0.0)
    return text[:-2] if text.endswith(".0") else text


def _points(points: Sequence[Sequence[float]]) -> str:
    return "[" + ", ".join(f"[{_number(x)}, {_number(y)}]" for x, y in points) + "]"


def _fact_text(task: GeneratedTask) -> str:
    return ", ".join(f"{k} {_number(v)}" for k, v in task.facts)


def scenario_text(task: GeneratedTask, seed: int) -> str:
    """The scenario file of ``task`` (written by the generator with ``seed``)."""
    obstacles = "[" + ", ".join(_points(o) for o in task.obstacles) + "]"
    ground = "  ground: 0.3\n" if task.plane == "traversal" else ""
    return (
        "format: vimiqp.scenario/1\n"
        f"name: {task.name}\n"
        "description: >\n"
        f"  Generated (issue #17), class {task.task_class}:\n"
        f"  {task.shape.describe()} (m). Facts: {_fact_text(task)}.\n"
        f"  Written by python -m vimiqp.suite.generate --seed {seed}; edit the generator,\n"
        "  not this file.\n"
        f"plane: {task.plane}\n"
        "object:\n"
        f"  vertices: {_points(task.shape.vertices)}\n"
        "  mass: 0.1\n"
        "environment:\n"
        f"  boundary: {_points(task.boundary)}\n"
        f"  obstacles: {obstacles}\n"
        f"start: [{', '.join(_number(v) for v in task.start)}]\n"
        f"goal: [{', '.join(_number(v) for v in task.goal)}]\n"
        "friction:\n"
        "  finger: 0.1\n"
        "  environment: 0.1\n"
        f"{ground}"
        "fingers:\n"
        "  count: 2\n"
        "planner:\n"
        "  slices: 7\n"
        "  slice_range: [-90, 90]\n"
        "  dt: 0.1\n"
        "  mccormick_segments: 12\n"
        "  time_limit: 60\n")


def suite_readme(tasks: Sequence[GeneratedTask], seed: int) -> str:
    """README.md of the folder: how it was made and one line per task."""
    per_class = {c: sum(t.task_class == c for t in tasks) for c in CLASSES}
    lines = [
        "# Generated benchmark suite (issue #17)", "",
        f"{len(tasks)} tasks, {max(per_class.values())} per class, written by "
        f"`python -m vimiqp.suite.generate --seed {seed} --per-class "
        f"{max(per_class.values())} --out scenarios/generated` (`make "
        "scenarios-generated-write`). Do not edit these files: change the generator "
        "(`vimiqp/suite/`, whose docstring says why each class has a solution) and write "
        "them again; `tests/suite/test_generated_files.py` checks that they are its output.",
        "", "`vimiqp bench --suite generated` (`make bench-generated`) plans and verifies "
        "every one and writes the table by class.", "",
        "| task | class | plane | object (m) |", "|---|---|---|---|"]
    lines += [f"| {t.name} | {t.task_class} | {t.plane} | {t.shape.describe()} |"
              for t in tasks]
    return "\n".join(lines) + "\n"


def write_suite(tasks: Sequence[GeneratedTask], folder: str | Path, seed: int) -> list[Path]:
    """Write NAME.yaml for every task and README.md into ``folder``; remove other .yaml
    files there (a smaller suite must not leave old tasks behind). Returns the paths."""
    folder = Path(folder)
    keep = {f"{t.name}.yaml" for t in tasks}
    for old in folder.glob("*.yaml"):
        if old.name not in keep:
            old.unlink()
    paths = [write_text_atomic(scenario_text(t, seed), folder / f"{t.name}.yaml")
             for t in tasks]
    paths.append(write_text_atomic(suite_readme(tasks, seed), folder / README))
    return paths
