"""Scenario stage: the problem's types (``model``, a leaf) and reading files (``reader``).

``from vimiqp.scenario.reader import load_scenario`` reads and validates a file; the types
are re-exported here. The reader is not imported here, so that the geometry the checks use
can import the types without a cycle.
"""

from vimiqp.scenario.model import (
    FORMAT,
    Environment,
    Fingers,
    Friction,
    ObjectShape,
    Plane,
    Point,
    Pose,
    Scenario,
)

__all__ = ["FORMAT", "Environment", "Fingers", "Friction", "ObjectShape", "Plane", "Point",
           "Pose", "Scenario"]
