"""The package as installed: the copy under test, its type stubs and marker, and a docstring on
every public name."""

import ast
import inspect
import os
from pathlib import Path

import pytest

import saco
import saco.distributed

PACKAGE = Path(saco.__path__[0])


def test_the_package_under_test_is_the_expected_copy():
    # ctest names the copy each run must import (the build tree's, or an installed one).
    expected = os.environ.get("SACO_EXPECT_PACKAGE_DIR")
    if not expected:
        pytest.skip("SACO_EXPECT_PACKAGE_DIR is not set")
    assert PACKAGE.resolve() == Path(expected).resolve()


def test_the_package_is_typed():
    assert (PACKAGE / "py.typed").is_file()
    for stub in ("__init__.pyi", "_saco.pyi", "distributed.pyi"):
        assert (PACKAGE / stub).is_file(), stub


def stub(name):
    """{name: node} of the top-level definitions of a stub, classes as {name: {member: node}}."""
    tree = ast.parse((PACKAGE / name).read_text(encoding="utf-8"))
    out = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            out[node.name] = node
        elif isinstance(node, ast.ImportFrom):
            for alias in node.names:
                out[alias.asname or alias.name] = node
        elif isinstance(node, ast.AnnAssign):
            out[node.target.id] = node
    return out


def members(cls_node):
    return {n.name: n for n in cls_node.body if isinstance(n, ast.FunctionDef)}


def stub_params(fn):
    a = fn.args
    return ([p.arg for p in a.posonlyargs + a.args if p.arg != "self"],
            [p.arg for p in a.kwonlyargs])


def runtime_params(fn):
    pos, kw = [], []
    for p in inspect.signature(fn).parameters.values():
        if p.name == "self":
            continue
        (kw if p.kind is p.KEYWORD_ONLY else pos).append(p.name)
    return pos, kw


def public(module):
    return [getattr(module, n) for n in module.__all__]


def test_the_stubs_name_what_the_modules_have():
    top = stub("__init__.pyi")
    for name in saco.__all__:
        assert name in top, f"saco.{name} is not in __init__.pyi"
    for name in ("load_map", "planners", "bench"):
        assert stub_params(top[name]) == runtime_params(getattr(saco, name)), name
    assert stub_params(stub("distributed.pyi")["bench"]) == \
        runtime_params(saco.distributed.bench)
    # Map: every public method and property, with the runtime's parameters.
    stubbed = members(top["Map"])
    for name, value in vars(saco.Map).items():
        if name.startswith("_") and name != "__init__":
            continue
        if name == "__init__" or callable(value) or isinstance(value, property):
            assert name in stubbed, f"saco.Map.{name} is not in __init__.pyi"
        if callable(value):
            assert stub_params(stubbed[name]) == runtime_params(value), name
    # The extension: its classes and functions.
    native = stub("_saco.pyi")
    for name in dir(saco._saco):
        if not name.startswith("__"):
            assert name in native, f"saco._saco.{name} is not in _saco.pyi"
    for cls in ("Map", "Result"):
        stubbed = members(native[cls])
        for name in dir(getattr(saco._saco, cls)):
            if not name.startswith("_"):
                assert name in stubbed, f"saco._saco.{cls}.{name} is not in _saco.pyi"


def test_every_public_name_has_a_docstring():
    missing = []

    def check(obj, label):
        if not (inspect.getdoc(obj) or "").strip():
            missing.append(label)

    check(saco, "saco")
    check(saco.distributed, "saco.distributed")
    for module in (saco, saco.distributed):
        for name in module.__all__:
            obj = getattr(module, name)
            label = f"{module.__name__}.{name}"
            check(obj, label)
            if not inspect.isclass(obj):
                continue
            for member, value in vars(obj).items():
                if member.startswith("_") and member != "__init__":
                    continue
                if callable(value) or isinstance(value, property):
                    check(value, f"{label}.{member}")
    assert not missing, f"no docstring: {missing}"
