"""The type stub (torrt/__init__.pyi) tells the truth: every name it declares exists with the
keywords it lists, and every public name of the module is declared."""
import ast
import inspect
import os
import re

import torrt

STUB = os.path.join(os.path.dirname(torrt.__file__), "__init__.pyi")


def stub_tree():
    with open(STUB) as f:
        return ast.parse(f.read())


def doc_params(func):
    """Parameter names from pybind11's signature line: 'name(a: T, b: T = 1, *, c: T = 2) -> R'."""
    first = func.__doc__.splitlines()[0]
    inner = first[first.index("(") + 1:first.rindex(")")]
    names = []
    depth = 0
    token = ""
    for ch in inner + ",":
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        if ch == "," and depth == 0:
            m = re.match(r"\s*(\*|\w+)", token)
            if m and m.group(1) not in ("*", "self"):
                names.append(m.group(1))
            token = ""
        else:
            token += ch
    return names


def stub_params(fn):
    a = fn.args
    return [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs if x.arg != "self"]


def test_every_stub_function_matches_the_module():
    tree = stub_tree()
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            assert stub_params(node) == doc_params(getattr(torrt, node.name)), node.name
        elif isinstance(node, ast.ClassDef):
            cls = getattr(torrt, node.name)
            assert inspect.isclass(cls), node.name
            for b in node.bases:
                if isinstance(b, ast.Name):
                    base = getattr(torrt, b.id, None) or __builtins__[b.id] if isinstance(__builtins__, dict) \
                        else getattr(torrt, b.id, None) or getattr(__import__("builtins"), b.id)
                    assert issubclass(cls, base), (node.name, b.id)
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    assert hasattr(cls, item.name), f"{node.name}.{item.name}"
                    is_property = any(isinstance(d, ast.Name) and d.id == "property" for d in item.decorator_list)
                    if not is_property and not item.name.startswith("__"):
                        assert stub_params(item) == doc_params(getattr(cls, item.name)), f"{node.name}.{item.name}"


def test_every_public_name_is_in_the_stub():
    declared = set()
    members = {}
    for node in stub_tree().body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            declared.add(node.name)
        if isinstance(node, ast.ClassDef):
            members[node.name] = {i.name for i in node.body if isinstance(i, ast.FunctionDef)}
    assert set(torrt.__all__) <= declared
    for name, names in members.items():
        cls = getattr(torrt, name)
        if issubclass(cls, BaseException):
            continue
        public = {n for n in vars(cls) if not n.startswith("_")}
        assert public <= names, f"{name}: {sorted(public - names)} missing from the stub"
