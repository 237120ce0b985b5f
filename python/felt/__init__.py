"""FELT: resolution-independent volumes from Python.

Fields are functions of 3D position built from ``felt.identity()``, constants, the
builtins of the FELT language (every one of ``felt help``, with its help text:
``help(felt.grad)``) and Python operators. Evaluate them at NumPy points, sample them
into caches, render them, or hand them to FELT scripts::

    import numpy as np, felt
    x = felt.identity()
    cloud = felt.sphere((0, 0, 0), 1) + 0.3 * felt.abs(felt.perlin(4 * x))
    cloud(np.zeros((1, 3), np.float32))        # -> array([1.], dtype=float32)
    felt.grad(cloud)                           # exact gradient, a vector field

See docs/python.md.
"""

from . import _felt
from ._felt import (Cache, Camera, Domain, Error, Field, Light, Particles, ScriptError, Shape, cache_from_array,
                    constant, matrixfield, run, run_source, sample, set_progress, set_threads, threads, vectorfield)
from ._wrappers import builtin_function, library_function, render

__version__ = _felt.__version__

# Every builtin of the registry, then every function of the standard library
# (lib/felt/*.felt) that no builtin shadows: module functions with FELT's help as
# their docstrings.
for _name, _doc, _overloads in _felt.registry():
    if _name not in globals():
        globals()[_name] = builtin_function(_name)
for _name in sorted({f[0] for f in _felt.library()}):
    if _name not in globals():
        globals()[_name] = library_function(_name)

# `from felt import *` brings everything but the names that would hide Python's own
# builtins (felt.min, felt.abs, felt.print, ... stay reachable as felt.<name>).
import builtins as _builtins
__all__ = sorted(n for n in globals() if not n.startswith("_") and not hasattr(_builtins, n)
                 and n not in ("builtin_function", "library_function"))
del _name, _doc, _overloads, _builtins
