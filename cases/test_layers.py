"""The repository's layers: solver < cases < verification, validation (< benchmarks).

Setup: every module of ``solver/`` and ``cases/`` (tests excepted), parsed, not imported; every top-level package
named by an ``import`` or ``from ... import`` in it, at module level or inside a function. Reference: the harness
(``cases/``) serves both layers and so names neither; the solver names none of the packages above it.
Verdict: no such import (the solver's own layers are checked by solver/tests/test_layers.py).
"""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ABOVE = {"solver": {"cases", "verification", "validation", "benchmarks"},
         "cases": {"verification", "validation", "benchmarks"}}


def _packages_imported(path):
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and not node.level and node.module:
            found.add(node.module.split(".")[0])
        elif isinstance(node, ast.Import):
            found.update(a.name.split(".")[0] for a in node.names)
    return found


MODULES = [(package, path) for package in ABOVE for path in sorted((ROOT / package).rglob("*.py"))
           if "tests" not in path.parts and not path.name.startswith("test_")]


@pytest.mark.parametrize("package,path", MODULES, ids=[str(p.relative_to(ROOT)) for _, p in MODULES])
def test_no_import_from_a_layer_above(package, path):
    wrong = _packages_imported(path) & ABOVE[package]
    assert not wrong, f"{path.relative_to(ROOT)} ({package}) imports {sorted(wrong)}, a layer above it"
