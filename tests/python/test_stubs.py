"""The generated type stubs name every public function and class, and parse."""

import ast
import os

import felt


def test_stubs_cover_the_module():
    path = os.path.join(os.path.dirname(felt.__file__), "__init__.pyi")
    tree = ast.parse(open(path).read())
    defined = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public = {n for n in dir(felt) if not n.startswith("_") and n not in ("builtin_function", "library_function")}
    public -= {"_felt"}
    assert public - defined == set()
    # Overloads come from the registry: grad has a scalar and a vector form.
    grads = [n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "grad"]
    assert len(grads) == 2 and all(g.decorator_list for g in grads)
    field_cls = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Field")
    assert {"__call__", "bounds", "gradient", "__matmul__"} <= {n.name for n in field_cls.body if isinstance(n, ast.FunctionDef)}
