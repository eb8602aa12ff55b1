"""YAML text of the tiny scene that the file-level tests edit: a 0.2 m square on the floor
of a 2 x 1 m box (sagittal plane, the format's defaults for everything else)."""

from __future__ import annotations


def square_in_box(name: str, goal: str = "[0, 0.1, 0]") -> str:
    """The scene named ``name``, starting at rest at x = 0 and ending at ``goal``."""
    return (f"name: {name}\n"
            "plane: sagittal\n"
            "object:\n"
            "  vertices: [[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]\n"
            "environment:\n"
            "  boundary: [[-1, 0], [1, 0], [1, 1], [-1, 1]]\n"
            "start: [0, 0.1, 0]\n"
            f"goal: {goal}\n")
