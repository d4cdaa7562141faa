"""The type stub fdi/__init__.pyi names what the module has: every class, function and attribute
it declares exists in fdi (so the stub cannot drift from the binding), and every public name of
fdi.__all__ is declared."""

import ast
import os

import fdi


def stub_tree():
    path = os.path.join(os.path.dirname(fdi.__file__), "__init__.pyi")
    with open(path) as f:
        return ast.parse(f.read())


def test_every_declared_name_exists(vehicle):
    # The Python classes set their attributes in __init__: an instance of each is checked.
    instances = {"Signatures": fdi.signatures(vehicle), "InputError": fdi.InputError("f", "k", "p")}
    tree = stub_tree()
    checked = 0
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            obj = instances.get(node.name, getattr(fdi, node.name))
            for item in node.body:
                name = item.target.id if isinstance(item, ast.AnnAssign) else getattr(item, "name", None)
                if name and name != "__init__":
                    assert hasattr(obj, name), f"{node.name}.{name} is in the stub, not in fdi"
                    checked += 1
        elif isinstance(node, ast.FunctionDef):
            assert callable(getattr(fdi, node.name)), node.name
            checked += 1
    assert checked > 80


def test_every_public_name_is_declared():
    declared = {n.name for n in stub_tree().body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    assert set(fdi.__all__) <= declared
