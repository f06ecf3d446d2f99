"""The type stubs (deforma/_deforma.pyi) name exactly what the module has."""

import ast
from pathlib import Path

import deforma

STUBS = Path(__file__).resolve().parents[1] / "deforma" / "_deforma.pyi"


def stub_names():
    tree = ast.parse(STUBS.read_text())
    top, classes = set(), {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            classes[node.name] = {
                n.name for n in node.body if isinstance(n, ast.FunctionDef) and not n.name.startswith("_")
            }
            top.add(node.name)
        elif isinstance(node, ast.FunctionDef):
            top.add(node.name)
    return top, classes


def test_the_stubs_match_the_module():
    top, classes = stub_names()
    assert top == set(deforma.__all__)
    for name in ("Scene", "Simulation"):
        runtime = {n for n in dir(getattr(deforma, name)) if not n.startswith("_")}
        assert classes[name] == runtime, name
