"""The solver's layers: every import goes down, and no module imports itself back through others.

Setup: every module of the solver package (tests excepted), parsed, not imported; every ``import`` and
``from ... import`` in it, at module level or inside a function (a lazy import is still a dependency).
Reference: the layer order of solver/__init__.py: core < sph, linalg < measure, sheet < effects < step < scene < run.
Within a layer a module may import another of the same package, but effects never import one another: adding
an effect touches no other effect. Verdict: no import to a higher layer and no cycle among modules.
"""
import ast
from pathlib import Path

import pytest

SOLVER = Path(__file__).resolve().parents[1]
RANK = {"core": 0, "sph": 1, "linalg": 1, "measure": 2, "sheet": 2, "effects": 3, "step": 4, "scene": 5, "run": 6}


def _modules():
    out = {}
    for path in sorted(SOLVER.rglob("*.py")):
        rel = path.relative_to(SOLVER.parent).with_suffix("")
        if "tests" in rel.parts:
            continue
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(name, path):
    """Solver modules imported by module ``name`` (dotted), resolved to modules of MODULES."""
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            if not base.startswith("solver"):
                continue
            for alias in node.names:
                candidate = f"{base}.{alias.name}"
                found.add(candidate if candidate in MODULES else base)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("solver"))
    return {m for m in found if m in MODULES and m != name}


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _layer(module):
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None


@pytest.mark.parametrize("module", sorted(GRAPH))
def test_imports_go_down(module):
    """A module imports its own package or a lower layer; an effect imports no other effect."""
    here = _layer(module)
    for dep in GRAPH[module]:
        there = _layer(dep)
        if here is None or there is None:  # solver/__init__.py imports nothing; nothing imports it as a module
            assert there is not None, f"{module} imports the top-level package"
            continue
        assert RANK[there] <= RANK[here], f"{module} (layer {here}) imports {dep} (layer {there}, higher)"
        if here == "effects" and there == "effects":
            assert dep == "solver.effects", f"effect {module} imports effect {dep}: effects never import one another"


def test_no_import_cycle():
    """Depth-first search over the module graph: no module reaches itself."""
    state = {}

    def visit(m, path):
        state[m] = "open"
        for dep in sorted(GRAPH[m]):
            if state.get(dep) == "open":
                cycle = path[path.index(dep):] + [dep]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if dep not in state:
                visit(dep, path + [dep])
        state[m] = "done"

    for m in sorted(GRAPH):
        if m not in state:
            visit(m, [m])


def test_every_package_says_its_layer():
    """Each subpackage's __init__ docstring says what it may import (a sentence starting "Layer:")."""
    for name, path in MODULES.items():
        if path.name == "__init__.py" and name != "solver":
            doc = ast.get_docstring(ast.parse(path.read_text())) or ""
            assert "Layer:" in doc, f"{path} does not say its layer"
