"""The type stubs (__init__.pyi, sky.pyi) describe the runtime API: every
public name and member on one side exists on the other."""

from __future__ import annotations

import ast
import inspect
import os
import subprocess
import sys
from pathlib import Path

import pytest

import skyband
import skyband.sky

PACKAGE = Path(skyband.__file__).parent
# Names that exist for type checkers only (none: the TypedDicts are real).
TYPING_ONLY: set = set()


def stub_tree(name: str) -> ast.Module:
    return ast.parse((PACKAGE / name).read_text(encoding="utf-8"))


def stub_names(tree: ast.Module) -> dict[str, ast.AST]:
    out = {}
    for node in tree.body:
        if isinstance(node, (ast.ClassDef, ast.FunctionDef)):
            out[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = node
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("skyband"):
            for a in node.names:
                if a.asname == a.name:  # explicit re-export
                    out[a.name] = node
    return {k: v for k, v in out.items() if not k.startswith("_") or k == "__version__"}


def class_members(node: ast.ClassDef) -> set[str]:
    return {
        n.name
        for n in node.body
        if isinstance(n, ast.FunctionDef) and (not n.name.startswith("_") or n.name in {"__iter__"})
    }


def runtime_members(cls: type) -> set[str]:
    own = set()
    for klass in cls.__mro__:
        if klass is object or klass.__module__ == "builtins":
            continue
        own |= {n for n in vars(klass) if not n.startswith("_")}
    return own


@pytest.mark.parametrize("module, stub", [(skyband, "__init__.pyi"), (skyband.sky, "sky.pyi")])
def test_stub_matches_runtime(module, stub):
    tree = stub_tree(stub)
    names = stub_names(tree)
    public = set(module.__all__)
    assert set(names) - TYPING_ONLY == public
    for name, node in names.items():
        if not isinstance(node, ast.ClassDef) or name in TYPING_ONLY:
            continue
        cls = getattr(module, name)
        declared = class_members(node)
        # Members a subclass inherits may be declared on its base in the stub.
        for base in node.bases:
            if isinstance(base, ast.Name) and base.id in names and isinstance(names[base.id], ast.ClassDef):
                declared |= class_members(names[base.id])
        actual = runtime_members(cls)
        assert declared - {"__iter__"} <= actual | {"__init__"}, (name, declared - actual)
        assert actual <= declared, (name, actual - declared)


def test_package_is_typed():
    assert (PACKAGE / "py.typed").is_file()


def test_signatures_accept_the_documented_keywords():
    from skyband.sky import CIEGeneral

    text = inspect.signature(CIEGeneral).parameters
    assert list(text)[:2] == ["type", "sun"]


def test_mypy_stubtest():
    """mypy's stubtest checks every signature of the stubs against the built
    module (PyO3 classes are disjoint bases, which stubs need not say)."""
    pytest.importorskip("mypy")
    env = {**os.environ, "MYPYPATH": ""}
    proc = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "skyband", "--concise"],
        capture_output=True,
        text=True,
        env=env,
        cwd=Path(__file__).parent,
    )
    errors = [
        line
        for line in proc.stdout.splitlines()
        if line.strip() and "disjoint base" not in line and not line.startswith("Found ")
    ]
    assert not errors, proc.stdout + proc.stderr
