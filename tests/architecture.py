"""The architecture rules of vimiqp, checked on the source's import statements (``ast``).

``import_graph(root, package)`` reads every module of a package tree; ``violations(graph)``
lists what breaks a rule. The rules (docs/design.md, "Module map"):

- the imports have no cycle, counting imports inside functions and the package
  ``__init__`` that importing a submodule runs;
- ``verify`` imports none of the planner's stages (geometry, roadmap, motion, contact,
  search, solver), so a bug it shares with the planner cannot pass unseen;
- only ``solver`` imports a solver interface (``highspy``, ``pyomo.opt``,
  ``pyomo.solvers``, ``pyomo.contrib``) or names ``SolverFactory``;
- matplotlib is imported only under ``render``;
- mujoco is imported only under ``simulate``;
- only ``cli`` prints: no ``print``, ``click.echo``, ``sys.stdout`` or ``sys.stderr``, and
  no ``rich`` elsewhere.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass, field
from pathlib import Path

SOLVER_INTERFACES = ("highspy", "pyomo.opt", "pyomo.solvers", "pyomo.contrib")
PLANNER_STAGES = ("geometry", "roadmap", "motion", "contact", "search", "solver")
PRINTING_NAMES = ("print",)
PRINTING_ATTRIBUTES = (("click", "echo"), ("click", "secho"), ("sys", "stdout"),
                       ("sys", "stderr"))


@dataclass
class Module:
    """One module: its dotted name, the modules it imports and what it uses."""

    name: str
    path: Path
    imports: set[str] = field(default_factory=set)  # dotted names, external ones included
    uses: set[str] = field(default_factory=set)  # 'print', 'click.echo', 'SolverFactory', ...


def module_name(path: Path, root: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def import_graph(root: Path, package: str) -> dict[str, Module]:
    """Every module of ``root/package`` with its imports, resolved to module names."""
    modules = {}
    for path in sorted((root / package).rglob("*.py")):
        module = Module(module_name(path, root), path)
        _read(module, ast.parse(path.read_text(encoding="utf-8"), str(path)),
              path.name == "__init__.py")
        modules[module.name] = module
    for module in modules.values():
        module.imports = {_resolve(name, modules) for name in module.imports}
        own = set(_parents(module.name, modules))  # already running when this one runs
        module.imports |= {p for name in set(module.imports) for p in _parents(name, modules)
                           if p not in own}
        module.imports.discard(module.name)
    return modules


def _read(module: Module, tree: ast.AST, is_package: bool) -> None:
    base = module.name if is_package else module.name.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            module.imports |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            source = _absolute(node, base)
            module.imports |= {f"{source}.{alias.name}" for alias in node.names}
            module.uses |= {alias.name for alias in node.names}
        elif isinstance(node, ast.Name) and node.id in (*PRINTING_NAMES, "SolverFactory"):
            module.uses.add(node.id)
        elif isinstance(node, ast.Attribute):
            if node.attr == "SolverFactory":
                module.uses.add("SolverFactory")
            if isinstance(node.value, ast.Name):
                module.uses.add(f"{node.value.id}.{node.attr}")


def _absolute(node: ast.ImportFrom, base: str) -> str:
    if not node.level:
        return node.module or ""
    parts = base.split(".")[: len(base.split(".")) - node.level + 1]
    return ".".join([*parts, *(node.module.split(".") if node.module else [])])


def _resolve(name: str, modules: dict[str, Module]) -> str:
    """``pkg.mod.Name`` -> ``pkg.mod`` when that is a module (``from pkg.mod import Name``
    runs pkg.mod); ``pkg.sub`` stays when it is a module itself; external names stay."""
    while name and name not in modules and "." in name:
        candidate = name.rpartition(".")[0]
        if not any(m == candidate or m.startswith(candidate + ".") for m in modules):
            return name
        name = candidate
    return name


def _parents(name: str, modules: dict[str, Module]) -> list[str]:
    """The package ``__init__`` modules that importing ``name`` runs first."""
    parts = name.split(".")
    return [".".join(parts[:k]) for k in range(1, len(parts)) if ".".join(parts[:k]) in modules]


def cycles(modules: dict[str, Module]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan), sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(modules[v].imports & modules.keys()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(modules):
        if v not in index:
            visit(v)
    return sorted(found)


def _in(name: str, package: str) -> bool:
    return name == package or name.startswith(package + ".")


def violations(modules: dict[str, Module], package: str = "vimiqp") -> list[str]:
    """Every broken rule, one line each naming the module and what it imports or uses."""
    found = [f"import cycle: {' -> '.join(c)}" for c in cycles(modules)]
    for m in modules.values():
        stage = m.name.removeprefix(package + ".").split(".")[0]
        for imported in sorted(m.imports):
            if stage == "verify" and any(_in(imported, f"{package}.{s}") for s in PLANNER_STAGES):
                found.append(f"{m.name} (verify) imports the planner's {imported}")
            if stage != "solver" and any(_in(imported, s) for s in SOLVER_INTERFACES):
                found.append(f"{m.name} imports the solver interface {imported} (only solver)")
            if stage != "render" and _in(imported, "matplotlib"):
                found.append(f"{m.name} imports {imported} (matplotlib only in render)")
            if stage != "simulate" and _in(imported, "mujoco"):
                found.append(f"{m.name} imports {imported} (mujoco only in simulate)")
            if stage != "cli" and _in(imported, "rich"):
                found.append(f"{m.name} imports {imported} (printing only in cli)")
        if stage != "solver" and "SolverFactory" in m.uses:
            found.append(f"{m.name} uses SolverFactory (only solver)")
        if stage != "cli":
            printing = [u for u in sorted(m.uses) if u in PRINTING_NAMES
                        or tuple(u.split(".")) in PRINTING_ATTRIBUTES]
            found += [f"{m.name} prints ({u}; printing only in cli)" for u in printing]
    return found
