"""The type stubs and docstrings cover the whole API, so an editor completes and explains
every call: the stub of the extension names exactly what it has, and every public name of
gyro_rig has a docstring."""

import ast
import inspect
import pathlib

import gyro_rig as g
from gyro_rig import _native

STUB = pathlib.Path(_native.__file__).with_name("_native.pyi")


def stub_names():
    tree = ast.parse(STUB.read_text())
    classes, functions = {}, set()
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            classes[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef) and not n.name.startswith("__")}
        elif isinstance(node, ast.FunctionDef):
            functions.add(node.name)
    return classes, functions


def public(obj):
    return {n for n in dir(obj) if not n.startswith("__")}


def test_the_stub_is_installed_and_names_everything_the_extension_has():
    assert STUB.is_file() and (STUB.parent / "py.typed").is_file()
    classes, functions = stub_names()
    for name, members in classes.items():
        cls = getattr(_native, name)
        if issubclass(cls, BaseException):
            continue
        assert members == public(cls), (name, members ^ public(cls))
    native_functions = {n for n in dir(_native) if callable(getattr(_native, n)) and not isinstance(getattr(_native, n), type)}
    assert functions == native_functions, functions ^ native_functions
    native_classes = {n for n in dir(_native) if isinstance(getattr(_native, n), type)}
    assert set(classes) == native_classes, set(classes) ^ native_classes


def test_every_public_name_has_a_docstring():
    for name in g.__all__:
        obj = getattr(g, name)
        assert inspect.getdoc(obj), name
        if isinstance(obj, type) and not issubclass(obj, BaseException):
            for member in public(obj):
                assert inspect.getdoc(getattr(obj, member)), f"{name}.{member}"
