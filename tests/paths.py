"""Where the tests find the repository's files, wherever in tests/ the test lives."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ROOT / "scenarios"  # the shipped scenarios, scenarios/*.yaml
BAD = ROOT / "tests" / "data" / "bad"  # scenario files with one mistake each
