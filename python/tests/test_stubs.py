"""The type stubs and docstrings: every public name is typed with the
parameters the extension really takes, and help() has something to say."""
import ast
import inspect
import pathlib
import re

import pytest

import motionsim
from motionsim import _core

STUB = pathlib.Path(_core.__file__).with_name("_core.pyi")


def stub_tree():
    return ast.parse(STUB.read_text())


def stub_functions(body):
    """name -> [(parameter names, defaults as text)] (one entry per overload)."""
    out = {}
    for node in body:
        if isinstance(node, ast.FunctionDef):
            args = node.args
            names = [a.arg for a in args.posonlyargs + args.args + args.kwonlyargs]
            defaults = [ast.unparse(d) for d in args.defaults] + [ast.unparse(d) for d in args.kw_defaults if d]
            out.setdefault(node.name, []).append((names, defaults))
    return out


def stub_names():
    names = set()
    for node in stub_tree().body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):  # an alias, e.g. UsageError = InvalidArgumentError
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return {n for n in names if not n.startswith("_") or n == "__version__"}


def signature_parameters(function):
    """Parameter names and defaults from pybind11's signature line,
    e.g. 'load(path: object, take: object = None) -> Motion'."""
    first = function.__doc__.splitlines()[0]
    match = re.match(r"^\w+\((.*)\) -> ", first)
    assert match, first
    names, defaults = [], []
    depth, current = 0, ""
    for char in match.group(1) + ",":
        if char in "([{":
            depth += 1
        elif char in ")]}":
            depth -= 1
        if char == "," and depth == 0:
            part = current.strip()
            current = ""
            if part in ("", "*"):
                continue
            name, _, rest = part.partition(":")
            names.append(name.strip())
            if "=" in rest:
                defaults.append(rest.split("=", 1)[1].strip())
            continue
        current += char
    return [n for n in names if n != "self"], defaults


def public_names():
    return {n for n in dir(_core) if not n.startswith("_") or n == "__version__"}


def test_every_public_name_is_typed_and_exported():
    assert public_names() == stub_names()
    assert set(motionsim.__all__) == public_names()


@pytest.mark.parametrize("name", sorted(n for n in dir(_core) if callable(getattr(_core, n))
                                        and not inspect.isclass(getattr(_core, n)) and not n.startswith("_")))
def test_function_parameters_match_the_stub(name):
    names, defaults = signature_parameters(getattr(_core, name))
    stubs = stub_functions(stub_tree().body)[name]
    for stub_names_, stub_defaults in stubs:
        assert stub_names_ == names, name
        # pybind11 shows defaults as their repr: None, 'utw', 1000, True, ...
        assert [d.replace('"', "'") for d in stub_defaults] == defaults, name


@pytest.mark.parametrize("cls", ["Motion", "DtwResult", "Evaluation"])
def test_class_members_match_the_stub(cls):
    node = next(n for n in stub_tree().body if isinstance(n, ast.ClassDef) and n.name == cls)
    stubbed = {n.name for n in node.body if isinstance(n, ast.FunctionDef)}
    actual = {n for n in dir(getattr(_core, cls)) if not n.startswith("_")}
    assert stubbed == actual
    from_arrays = stub_functions(node.body).get("from_arrays")
    if from_arrays:
        names, defaults = signature_parameters(_core.Motion.from_arrays)
        assert from_arrays[0][0] == names
        assert [d.replace('"', "'") for d in from_arrays[0][1]] == defaults


@pytest.mark.parametrize("name", sorted(public_names() - {"__version__", "METRICS", "PAPER_JOINTS"}))
def test_help_explains(name):
    obj = getattr(motionsim, name)
    doc = inspect.getdoc(obj)
    assert doc and len(doc) > 40, name
    if inspect.isclass(obj) and not issubclass(obj, BaseException):
        for member in dir(obj):
            if not member.startswith("_"):
                assert inspect.getdoc(getattr(obj, member)), f"{name}.{member}"


def test_module_help_and_constants():
    assert "compare" in motionsim.__doc__ and "GIL" in motionsim.__doc__
    assert len(motionsim.METRICS) == 19 and motionsim.METRICS[0] == "pearson-euler"
    assert motionsim.PAPER_JOINTS[0] == "root" and len(motionsim.PAPER_JOINTS) == 9
    assert re.fullmatch(r"\d+\.\d+\.\d+", motionsim.__version__)
