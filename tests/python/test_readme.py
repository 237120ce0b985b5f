"""The README's Python example runs as written (from a scratch directory: the
script's path is made absolute)."""

import os
import re

import numpy as np

from conftest import source_path


def test_readme_example():
    readme = open(source_path("README.md")).read()
    code = re.search(r"## From Python\n\n```python\n(.*?)```", readme, re.S).group(1)
    code = code.replace('"examples/', '"' + source_path("examples") + "/")
    scope = {}
    exec(compile(code, "README.md", "exec"), scope)
    assert scope["values"].shape == (1_000_000,) and scope["normals"].shape == (1_000_000, 3)
    assert scope["image"].shape == (120, 160, 4) and os.path.getsize("cloud.exr") > 0
    assert os.path.getsize("pyroclastic_sphere.png") > 0            # the script's own render
    assert scope["v"]["density"]((0, 0, 0)) > 0
    assert np.array_equal(scope["grid"], scope["cloud"](scope["d"].centres()))
