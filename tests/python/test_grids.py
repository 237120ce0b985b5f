"""Domains, caches and NumPy: sampling, zero-copy views, arrays as caches, .vdb."""

import gc

import numpy as np
import pytest

import felt

x = felt.identity()
D = felt.Domain((-1, -2, -1), (2, 4, 3), cells=(8, 16, 12))


def test_domain():
    assert D.cells == (8, 16, 12) and D.cell_count == 8 * 16 * 12
    assert D.cell_size == (0.25, 0.25, 0.25)
    c = D.centres()
    assert c.shape == (8, 16, 12, 3)
    assert np.allclose(c[0, 0, 0], [-0.875, -1.875, -0.875]) and np.allclose(c[7, 15, 11], [0.875, 1.875, 1.875])
    assert D.contains((0, 0, 0)) and not D.contains((0, 0, 5))
    assert felt.Domain((0, 0, 0), (1, 1, 1), cell_size=0.1).cells == (10, 10, 10)
    assert felt.Domain((0, 0, 0), (1, 1, 1), cell_size=np.float32(0.25)).cells == (4, 4, 4)
    assert felt.Domain((0, 0, 0), (1, 2, 1), cell_size=(0.5, 0.5, 0.25)).cells == (2, 4, 4)
    with pytest.raises(ValueError):
        felt.Domain((0, 0, 0), (1, 1, 1))
    with pytest.raises(felt.Error):
        felt.Domain((0, 0, 0), (-1, 1, 1), cell_size=0.1)


def test_sample_is_the_field_at_cell_centres():
    f = felt.sphere((0, 0, 0), 1) + felt.compose(felt.perlin(), 3 * x)
    a = felt.sample(f, D)
    assert a.shape == (8, 16, 12) and a.dtype == np.float32
    assert np.array_equal(a, f(D.centres()))
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0, 0] = 1
    v = felt.sample(felt.grad(f), D)
    assert v.shape == (8, 16, 12, 3) and np.array_equal(v, felt.grad(f)(D.centres()))


def test_cache_views_are_snapshots_without_copies():
    c = felt.scalarcache(D)
    assert np.all(c.array() == 0)
    felt.cachewrite(c, x[0])
    before = c.array()
    assert np.array_equal(before, D.centres()[..., 0])
    assert np.shares_memory(before, c.array())                        # a view, not a copy
    c.write(x[1])                                                      # the old view keeps the old values
    assert np.array_equal(before, D.centres()[..., 0]) and np.array_equal(c.array(), D.centres()[..., 1])
    r = c.read()
    assert np.array_equal(r(D.centres()), D.centres()[..., 1])        # trilinear is exact at centres
    del c, r
    gc.collect()
    assert before[3, 4, 5] == D.centres()[3, 4, 5, 0]                 # the view keeps its grid alive


def test_arrays_become_caches_without_copies_where_the_layout_allows():
    values = np.asfortranarray(np.random.default_rng(1).standard_normal((8, 16, 12)).astype(np.float32))
    c = felt.cache_from_array(values, D, background=-1)
    assert np.shares_memory(c.array(), values)
    assert not values.flags.writeable                                  # the grid owns it now
    f = c.read()
    assert np.allclose(f(D.centres()), values, rtol=1e-5, atol=1e-6)   # world -> index rounds
    assert f((0, 0, 10)) == -1.0                                       # the background outside
    copied = np.ascontiguousarray(values)                             # C order: copied
    c2 = felt.cache_from_array(copied, D)
    assert not np.shares_memory(c2.array(), copied) and copied.flags.writeable
    assert np.array_equal(c2.array(), values)
    vec = np.random.default_rng(2).standard_normal((12, 16, 8, 3)).astype(np.float32).transpose(2, 1, 0, 3)
    cv = felt.cache_from_array(vec, D, background=(0, 0, 1))
    assert cv.type == "vector" and np.shares_memory(cv.array(), vec)
    assert np.allclose(cv.read()(D.centres()), vec, rtol=1e-5, atol=1e-6)
    assert np.array_equal(felt.cache_from_array(vec.astype(np.float64), D).array(), vec)  # converted
    with pytest.raises(ValueError, match=r"expected shape \(8, 16, 12\) or \(8, 16, 12, 3\).*got \(16, 8, 12\)"):
        felt.cache_from_array(np.zeros((16, 8, 12), np.float32), D)
    with pytest.raises(felt.Error, match="outside must be"):
        felt.cache_from_array(values, D, outside="wrap")


def test_periodic_and_extrapolating_caches_from_arrays():
    values = np.asfortranarray(D.centres()[..., 0] * 2 + 1)
    e = felt.cache_from_array(values, D, outside="extrapolate").read()
    assert abs(e((3, 0, 0)) - 7) < 1e-4                                # an affine field continues exactly
    p = felt.cache_from_array(values, D, outside="periodic").read()
    assert p((0.125, 0, 0)) == p((2.125, 0, 0))


def test_a_cache_reads_nan_at_a_nan_point_whatever_its_outside():
    values = np.asfortranarray(D.centres()[..., 0] * 2 + 1)
    for outside in ("background", "extrapolate", "periodic"):
        f = felt.cache_from_array(values, D, background=5, outside=outside).read()
        got = f(np.array([[np.nan, 0, 0], [0.125, 0, 0], [np.inf, 0, 0]], np.float32))
        assert np.isnan(got[0]) and np.isfinite(got[1]), outside
        assert np.isnan(f.gradient(np.array([[0, np.nan, 0]], np.float32))).all(), outside
        if outside != "extrapolate":
            assert got[2] == 5  # infinitely far is outside: the background


def test_vdb_round_trip():
    f = felt.sphere((0, 0, 0), 1.2) + felt.compose(felt.perlin(), 2 * x)
    c = felt.scalarcache(D)
    felt.cachewrite(c, f)
    felt.writecache(c, "cloud.vdb", "density")
    back = felt.readcache("cloud.vdb", "density")
    assert back.domain.cells == D.cells
    assert np.array_equal(back.array(), c.array())
