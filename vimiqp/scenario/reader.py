"""Reading scenario files: YAML text to a validated ``Scenario`` (see docs/scenario-format.md).

Every error is a ``ScenarioError`` naming the file, the key, the line where known, what
was expected and what was found.
"""

from __future__ import annotations

from pathlib import Path

from vimiqp.errors import ScenarioError
from vimiqp.scenario.checks import parse_scenario
from vimiqp.scenario.model import Scenario

__all__ = ["load_scenario"]


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file; raise ScenarioError naming file and key."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ScenarioError(str(path), "<file>", f"cannot be read ({exc.strerror})") from None
    except UnicodeDecodeError as exc:
        raise ScenarioError(str(path), "<file>", "expected UTF-8 text (got the byte "
                            f"0x{exc.object[exc.start]:02x} at offset {exc.start})") from None
    return parse_scenario(text, str(path))
