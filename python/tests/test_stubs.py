"""The type stubs (musculotendon/_musculotendon.pyi) are the extension module: every public
function and class of one is in the other, with the same parameter names, kinds and defaults,
and every class's methods and properties, so that editors complete what runs."""

import ast
import inspect
import os

import pytest

import musculotendon as mt
from musculotendon import _musculotendon as ext

STUBS = os.path.join(os.path.dirname(mt.__file__), "_musculotendon.pyi")


def stub_tree():
    with open(STUBS) as f:
        return ast.parse(f.read())


def stub_parameters(function):
    """(name, kind, default or None) of a stub's parameters, `self` left out."""
    a = function.args
    out = []
    positional = a.posonlyargs + a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + list(a.defaults)
    for i, (arg, default) in enumerate(zip(positional, defaults)):
        kind = "positional_only" if i < len(a.posonlyargs) else "positional_or_keyword"
        out.append((arg.arg, kind, default))
    out += [(arg.arg, "keyword_only", d) for arg, d in zip(a.kwonlyargs, a.kw_defaults)]
    return [p for p in out if p[0] not in ("self", "cls")]


def literal(node):
    if node is None:
        return inspect.Parameter.empty
    if isinstance(node, ast.Constant) and node.value is Ellipsis:
        return Ellipsis
    return ast.literal_eval(node)


def check(name, stub, runtime):
    """The stub's signature against the runtime's (a `**parameters` runtime takes the stub's
    extra keywords: the Millard curves' properties)."""
    ours = stub_parameters(stub)
    theirs = [p for p in inspect.signature(runtime).parameters.values() if p.name not in ("self", "cls")]
    var_keyword = [p for p in theirs if p.kind == inspect.Parameter.VAR_KEYWORD]
    theirs = [p for p in theirs if p.kind != inspect.Parameter.VAR_KEYWORD]
    named = {p.name: p for p in theirs}
    for pname, kind, default in ours:
        if pname not in named:
            assert var_keyword and kind == "keyword_only", f"{name}: stub parameter `{pname}` does not exist"
            continue
        p = named[pname]
        # (PyO3 reports the receiver's `/` on methods; a positional-only stub marks the same.)
        assert p.kind.name.lower() == kind or (kind == "positional_only" and p.kind.name == "POSITIONAL_OR_KEYWORD"), \
            f"{name}: `{pname}` is {p.kind.name} at runtime, {kind} in the stub"
        d = literal(default)
        if d is not Ellipsis:
            assert d == p.default, f"{name}: `{pname}` defaults to {p.default!r}, the stub says {d!r}"
    missing = set(named) - {p[0] for p in ours}
    assert not missing, f"{name}: parameters {missing} are not in the stub"


def test_every_function_and_class_is_stubbed_and_nothing_else():
    tree = stub_tree()
    stubbed = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public = {n for n in dir(ext) if not n.startswith("_")}
    assert public - stubbed == set(), "not in the stubs"
    assert stubbed - public == set(), "stubbed but not in the module"
    assert set(mt.__all__) == public


@pytest.mark.parametrize("node", [n for n in stub_tree().body if isinstance(n, ast.FunctionDef)], ids=lambda n: n.name)
def test_function_signatures_match(node):
    check(node.name, node, getattr(ext, node.name))


@pytest.mark.parametrize("node", [n for n in stub_tree().body if isinstance(n, ast.ClassDef)], ids=lambda n: n.name)
def test_class_members_match(node):
    cls = getattr(ext, node.name)
    members = {n.name: n for n in node.body if isinstance(n, ast.FunctionDef)}
    runtime = {n for n in vars(cls) if not n.startswith("_")}
    assert runtime - set(members) == set(), f"{node.name}: not in the stub"
    assert set(members) - runtime - {"__init__"} == set(), f"{node.name}: stubbed but not in the class"
    for name, method in members.items():
        if any(isinstance(d, ast.Name) and d.id == "property" for d in method.decorator_list):
            continue
        check(f"{node.name}.{name}", method, cls if name == "__init__" else getattr(cls, name))
