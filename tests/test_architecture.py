"""The import rules of tests/architecture.py hold for vimiqp, and each one is enforced: a
small package that breaks one rule is reported for that rule."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.architecture import import_graph, violations

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_vimiqp_keeps_every_import_rule() -> None:
    assert violations(import_graph(ROOT, "vimiqp")) == []


def test_every_stage_is_a_package() -> None:
    """The layout shows the pipeline: only the shared modules sit at the top."""
    top = sorted(p.stem for p in (ROOT / "vimiqp").glob("*.py") if p.stem != "__init__")
    assert top == ["constants", "errors", "fileio", "finger_limits", "numerics", "options"]
    # The plan file and the solver adapter are shared by every stage too; each grew into a
    # package (model, stats, io; session, compiled).
    assert (ROOT / "vimiqp" / "planfile" / "__init__.py").is_file()
    assert (ROOT / "vimiqp" / "solver" / "__init__.py").is_file()


def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    for name, text in {"pkg/__init__.py": "", **files}.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return tmp_path


BROKEN = {
    "cycle": ({"pkg/a.py": "from pkg.b import x\n",
               "pkg/b.py": "def f():\n    from pkg import a\n"}, "import cycle"),
    "cycle through an __init__": ({"pkg/s/__init__.py": "from pkg.s.reader import load\n",
                                   "pkg/s/model.py": "", "pkg/s/reader.py": "from pkg.g import c\n",
                                   "pkg/g/__init__.py": "",
                                   "pkg/g/c.py": "from pkg.s.model import T\n"}, "import cycle"),
    "verify imports geometry": ({"pkg/verify/__init__.py": "",
                                 "pkg/verify/rules.py": "from pkg.geometry import collision\n",
                                 "pkg/geometry/__init__.py": "",
                                 "pkg/geometry/collision.py": ""}, "(verify) imports"),
    "highspy outside solver": ({"pkg/contact.py": "import highspy\n"}, "solver interface"),
    "SolverFactory outside solver": ({"pkg/contact.py":
                                      "import pyomo.environ as pyo\npyo.SolverFactory('x')\n"},
                                     "uses SolverFactory"),
    "matplotlib outside render": ({"pkg/runs.py": "from matplotlib.figure import Figure\n"},
                                  "matplotlib only in render"),
    "mujoco outside simulate": ({"pkg/runs.py": "def f():\n    import mujoco\n"},
                                "mujoco only in simulate"),
    "print outside cli": ({"pkg/search.py": "def f():\n    print('hi')\n"}, "prints"),
    "stderr outside cli": ({"pkg/search.py": "import sys\nsys.stderr.write('x')\n"}, "prints"),
}


@pytest.mark.parametrize("case", sorted(BROKEN))
def test_a_broken_rule_is_reported(tmp_path: Path, case: str) -> None:
    files, expected = BROKEN[case]
    found = violations(import_graph(_package(tmp_path, files), "pkg"), "pkg")
    assert len(found) >= 1 and all(expected in line for line in found), found


def test_the_same_code_in_its_own_stage_is_allowed(tmp_path: Path) -> None:
    files = {"pkg/solver.py": "import highspy\nimport pyomo.environ as pyo\npyo.SolverFactory\n",
             "pkg/render/__init__.py": "", "pkg/render/plot.py": "import matplotlib\n",
             "pkg/simulate/__init__.py": "", "pkg/simulate/run.py": "import mujoco\n",
             "pkg/cli/__init__.py": "", "pkg/cli/main.py": "import rich\nprint('ok')\n"}
    assert violations(import_graph(_package(tmp_path, files), "pkg"), "pkg") == []
