"""Bad input from Python: one clear exception, never a crash, never a half-written file."""

import os

import numpy as np
import pytest

import felt

x = felt.identity()


def test_missing_and_corrupt_files():
    with pytest.raises(felt.Error, match="cannot read 'missing.obj'"):
        felt.readshape("missing.obj")
    with open("bad.vdb", "wb") as f:
        f.write(b"\x20BDV" + os.urandom(200))
    with pytest.raises(felt.Error, match="bad.vdb"):
        felt.readcache("bad.vdb")
    with pytest.raises(felt.Error):
        felt.readparticles("bad.vdb")


def test_a_domain_too_large_for_memory():
    huge = felt.Domain((0, 0, 0), (1, 1, 1), cells=(100_000, 100_000, 100_000))
    with pytest.raises(felt.Error, match="scalarcache"):
        felt.scalarcache(huge)
    with pytest.raises(felt.Error):
        felt.sample(x[0], huge)


def test_wrong_arguments_are_type_errors():
    with pytest.raises(TypeError, match="candidates are"):
        felt.sphere("origin", 1)
    with pytest.raises(TypeError):
        felt.grad(felt.grad(felt.grad(x[0])))                      # no gradient of a matrix field
    with pytest.raises(TypeError):
        felt.render(felt.camera((0, 0, 4), (0, 0, 0)), 1.0, felt.Domain((0, 0, 0), (1, 1, 1), cell_size=1), stepp=0.1)
    with pytest.raises(TypeError, match="share one type"):
        felt.run_source("param float r = 1;", params={"r": [1.0, "two"]})
    with pytest.raises(TypeError, match="no value for a Python"):
        felt.sphere(object(), 1)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        felt.Particles(np.zeros((4, 4)))
    # An empty list fits any array, and nothing else.
    with pytest.raises(TypeError):
        felt.sphere([], 1)
    with pytest.raises(felt.ScriptError, match="the value given"):
        felt.run_source("param float r = 1;", params={"r": []})
    script = "param vector[] xs = positions(scatterparticles(domain((0, 0, 0), (1, 1, 1), (0, 0, 0), 1, 1, 1), 2, 0));"
    assert felt.run_source(script)["xs"].shape == (2, 3)
    assert felt.run_source(script, params={"xs": []})["xs"].shape == (0, 3)
    with pytest.raises(TypeError, match="empty list"):
        felt.run_source("float y = size(k);", globals={"k": []})
    # Arguments pybind11 cannot convert are named, never "Unable to cast".
    with pytest.raises(TypeError, match=r"Domain: cells must be three whole numbers, got \(1.5, 2, 2\)"):
        felt.Domain((0, 0, 0), (1, 1, 1), cells=(1.5, 2, 2))
    with pytest.raises(TypeError, match="Domain: cell_size must be a number or three numbers"):
        felt.Domain((0, 0, 0), (1, 1, 1), cell_size="small")
    with pytest.raises(ValueError, match=r"the integer 1180591620717411303424 does not fit FELT's int \(64 bits\)"):
        felt.run_source("param int n = 1;", params={"n": 2**70})


def test_absurd_parameters_are_refused():
    d = felt.Domain((-1, -1, -1), (2, 2, 2), cell_size=0.5)
    with pytest.raises(felt.Error):
        felt.fftnoise(d, -1.0)
    with pytest.raises(felt.Error, match="matrix"):
        felt.sample(felt.grad(felt.grad(x[0])), d)
    with pytest.raises(ValueError):
        felt.Domain((0, 0, 0), (1, 1, 1), cells=(0, 4, 4))


def test_nan_flows_through_without_harm():
    f = felt.sqrt(x[0])
    v = f(np.array([[-1, 0, 0], [4, 0, 0]], np.float32))
    assert np.isnan(v[0]) and v[1] == 2
    assert np.isnan(felt.maximum(f, felt.Domain((-1, 0, 0), (2, 1, 1), cell_size=0.5)))


def test_a_failed_render_leaves_no_file():
    cam = felt.camera((0, 0, 4), (0, 0, 0), (0, 1, 0), 40, 8, 8)
    with pytest.raises(felt.Error):
        felt.render(cam, 1.0, felt.Domain((0, 0, 0), (1, 1, 1), cell_size=1), "out.png", sampling="sideways")
    assert not os.path.exists("out.png") and os.listdir(".") == []


def test_shapes_refuse_non_finite_vertices():
    with pytest.raises(ValueError, match="vertex 1 has a coordinate that is not finite"):
        felt.Shape(np.array([[0, 0, 0], [np.nan, 0, 0], [0, 1, 0]], dtype=np.float32), np.array([[0, 1, 2]]))


def test_a_huge_broadcast_view_is_a_memory_error_not_a_crash():
    # 2 x 10^10 points in 24 bytes: their float32 copy and the values would need 320 GB.
    points = np.broadcast_to(np.float64([0.1, 0.2, 0.3]), (20_000_000_000, 3))
    with pytest.raises(MemoryError, match="20000000000 points need up to"):
        felt.sphere((0, 0, 0), 1)(points)
