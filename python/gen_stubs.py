"""Writes the felt package's type stubs (__init__.pyi) from the built module: the
classes' methods as pybind11 documents them, every builtin's overloads from the
registry and every standard-library function from its signature, so editors complete
names and check argument types.

    PYTHONPATH=build/python python3 -P python/gen_stubs.py build/python/felt/__init__.pyi
"""

import os
import re
import sys

import felt
from felt import _felt

# FELT types as parameters accept more than they return: a number is a scalarfield,
# a 3-sequence a vector.
PARAM = {
    "int": "int", "float": "float", "bool": "bool", "string": "str",
    "vector": "Vec3Like", "matrix": "Mat3Like",
    "scalarfield": "Field | float", "vectorfield": "Field | Vec3Like", "matrixfield": "Field | Mat3Like",
    "domain": "Domain", "scalarcache": "Cache", "vectorcache": "Cache", "camera": "Camera", "light": "Light",
    "shape": "Shape", "particles": "Particles", "void": "None",
}
RESULT = dict(PARAM, vector="tuple[float, float, float]", matrix="Mat3",
              scalarfield="Field", vectorfield="Field", matrixfield="Field")
ARRAY_RESULT = {"float": "NDArray[np.float32]", "int": "NDArray[np.int64]", "vector": "NDArray[np.float32]"}


def annotation(felt_type, table):
    if felt_type == "T[]":
        return "Sequence[Any]"
    if felt_type.endswith("[]"):
        element = felt_type[:-2]
        if table is RESULT:
            return ARRAY_RESULT.get(element, "list[%s]" % RESULT[element])
        return "Sequence[%s] | NDArray[Any]" % PARAM[element]
    return table[felt_type]


def safe(name):
    return name + "_" if name in ("lambda", "from", "in", "is", "not", "and", "or", "if", "else", "class") else name


def builtin_stubs(out):
    for name, doc, overloads in _felt.registry():
        if name == "render":
            continue  # a Python function of its own (below)
        many = len(overloads) > 1
        for result, params, variadic in overloads:
            if many:
                out.append("@overload")
            if variadic:
                out.append("def %s(*values: Any) -> None: ..." % name)
                continue
            # FELT allows a required parameter after optional ones (positionally);
            # Python does not, so the stub marks those optional too.
            args, optional = [], False
            for p, t, has_default in params:
                optional = optional or has_default
                args.append("%s: %s%s" % (safe(p), annotation(t, PARAM), " = ..." if optional else ""))
            result_type = "NDArray[np.float32]" if name == "render" else annotation(result, RESULT)
            out.append("def %s(%s) -> %s:\n    \"\"\"%s\"\"\"" % (name, ", ".join(args), result_type, doc.replace('"""', "'''")))
        out.append("")


def library_stubs(out, taken):
    functions = {}
    for name, signature, comment in _felt.library():
        if name not in taken:
            functions.setdefault(name, []).append((signature, comment))
    for name, entries in sorted(functions.items()):
        for signature, comment in entries:
            m = re.match(r"(\S+) (\w+)\((.*)\)", signature)
            result, params = m.group(1), [p.split() for p in m.group(3).split(",") if p.strip()]
            if len(entries) > 1:
                out.append("@overload")
            args = ", ".join("%s: %s" % (safe(p[1]), annotation(p[0], PARAM)) for p in params)
            first = comment.split("\n")[0].replace('"""', "'''")
            out.append("def %s(%s) -> %s:\n    \"\"\"%s\"\"\"" % (name, args, annotation(result, RESULT), first))
        out.append("")


def class_stubs(out):
    """The classes, from their pybind11 docstrings ("name(self: felt._felt.X, a: T) -> R")."""
    def clean(text):
        text = text.replace("felt._felt.", "").replace("numpy.ndarray", "NDArray[Any]").replace("numpy.", "np.")
        text = re.sub(r"List\[float\[3\]\]", "Vec3Like", text)
        text = re.sub(r"Tuple\[int, int, int\]|List\[int\[3\]\]", "tuple[int, int, int]", text)
        text = re.sub(r"NDArray\[Any\]\[(np\.\w+)\]", r"NDArray[\1]", text)
        text = re.sub(r"= \[[^\]]*\]|= \{\}", "= ...", text)             # list and dict defaults
        text = re.sub(r"\bhandle\b|\bobject\b", "Any", text)
        text = re.sub(r"\barg0\b", "other", text)
        return text

    # What pybind11 cannot say: the operators make fields, evaluation gives arrays.
    returns = {"__call__": "NDArray[np.float32] | float", "gradient": "NDArray[np.float32]",
               "bounds": "tuple[Any, Any]"}

    for cls in (felt.Field, felt.Domain, felt.Cache, felt.Shape, felt.Particles, felt.Camera, felt.Light):
        out.append("class %s:" % cls.__name__)
        out.append('    """%s"""' % (cls.__doc__ or "").split("\n")[0])
        if cls is felt.Field:
            out.append("    def __init__(self) -> None: ...")
        for attr, value in sorted(vars(cls).items()):
            if isinstance(value, property):
                doc = value.fget.__doc__ or ""
                m = re.search(r"-> ([^\n]+)", doc)
                out.append("    @property\n    def %s(self) -> %s: ..." % (attr, clean(m.group(1)) if m else "Any"))
            elif callable(value) and (not attr.startswith("_") or attr in ("__init__", "__call__", "__getitem__", "__len__")
                                      or re.match(r"__(r?)(add|sub|mul|truediv|pow|matmul)__|__neg__|__pos__", attr)):
                doc = value.__doc__ or ""
                sigs = [line for line in doc.split("\n") if line.startswith(attr + "(")]
                for sig in sigs[:1] if len(sigs) == 1 else sigs[1:]:
                    sig = re.sub(r"^\d+\. ", "", sig)
                    sig = clean(re.sub(r"self: [\w.]+", "self", sig))
                    if attr == "__init__" and "->" in sig:
                        sig = sig[:sig.rindex("->")] + "-> None"
                    if cls is felt.Field and "->" in sig:
                        result = returns.get(attr, "Field" if attr.startswith("__") else None)
                        if result:
                            sig = sig[:sig.rindex("->")] + "-> " + result
                    out.append("    %sdef %s: ..." % ("@overload\n    " if len(sigs) > 1 else "", sig))
        out.append("")


def main(path):
    out = ['"""Type stubs of the felt package, generated by python/gen_stubs.py from the built module."""',
           "from typing import Any, Sequence, overload",
           "import numpy as np",
           "from numpy.typing import NDArray",
           "",
           "Vec3Like = Sequence[float] | NDArray[Any]",
           "Mat3Like = Sequence[Sequence[float]] | NDArray[Any]",
           "Mat3 = tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]]",
           "__version__: str",
           "",
           "class Error(RuntimeError): ...",
           "class ScriptError(Error):",
           "    file: str | None",
           "    line: int",
           "    column: int",
           "    message: str",
           ""]
    class_stubs(out)
    out += ["def constant(value: float | Vec3Like | Mat3Like) -> Field: ...",
            "def vectorfield(x: Field | float, y: Field | float, z: Field | float) -> Field: ...",
            "def matrixfield(row0: Field | Vec3Like, row1: Field | Vec3Like, row2: Field | Vec3Like) -> Field: ...",
            "def sample(field: Field, domain: Domain) -> NDArray[np.float32]: ...",
            "def cache_from_array(array: NDArray[Any], domain: Domain, background: float | Vec3Like | None = None,"
            " outside: str = 'background') -> Cache: ...",
            "def run(path: str, params: dict[str, Any] | None = None, *, max_steps: int = 0, time_limit: float = 0.0,"
            " sandbox: str = '', allow_read: list[str] = ...) -> dict[str, Any]: ...",
            "def run_source(text: str, params: dict[str, Any] | None = None, globals: dict[str, Any] | None = None,"
            " name: str = '<python>', *, max_steps: int = 0, time_limit: float = 0.0, sandbox: str = '',"
            " allow_read: list[str] = ...) -> dict[str, Any]: ...",
            "def render(camera: Camera, density: Field | float, bounds: Domain, path: str | None = None,"
            " **settings: Any) -> NDArray[np.float32]: ...",
            "def set_threads(threads: int) -> None: ...",
            "def threads() -> int: ...",
            "def set_progress(enabled: bool) -> None: ...",
            ""]
    builtin_stubs(out)
    library_stubs(out, {name for name, _, _ in _felt.registry()})
    text = "\n".join(out) + "\n"
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


if __name__ == "__main__":
    main(sys.argv[1])
