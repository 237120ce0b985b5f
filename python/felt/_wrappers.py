"""Python functions over the extension's generic calls (kept apart from __init__,
whose namespace holds FELT builtins named float, int, min, max, abs, print, ...)."""

from . import _felt


def builtin_function(name):
    """A module function that calls the FELT builtin `name`."""
    def call(*args, **kwargs):
        return _felt.call(name, *args, **kwargs)
    call.__name__ = call.__qualname__ = name
    call.__module__ = "felt"
    call.__doc__ = _felt.help(name)
    return call


def library_function(name):
    """A module function that calls the standard-library function `name`."""
    def call(*args):
        return _felt.call_library(name, *args)
    call.__name__ = call.__qualname__ = name
    call.__module__ = "felt"
    call.__doc__ = _felt.help(name)
    return call


def render(camera, density, bounds, path=None, **settings):
    """Ray-march density (and emission, scattering, lights, ...) into an image.

    Returns the image as an (H, W, 4) float32 array of premultiplied linear RGBA
    (A = 1 - T), rows top to bottom; with `path` (.exr or .png) it also writes the file.
    With integrator="volpath" it returns (image, aovs): aovs maps "albedo", "depth",
    "transmittance", "variance" and "samples" to (H, W, C) arrays (docs/rendering.md).
    The settings are those of FELT's render() (see below).
    """
    return _felt.call("render", path or "", camera, density, bounds, **settings)


render.__doc__ += "\n" + _felt.help("render")
