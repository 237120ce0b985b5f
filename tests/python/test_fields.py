"""Fields from Python: operators as in FELT, exact derivatives, evaluation into NumPy."""

import numpy as np
import pytest

import felt

rng = np.random.default_rng(7)
P = rng.uniform(-2, 2, size=(1000, 3)).astype(np.float32)
x = felt.identity()


def test_identity_and_constants_are_exact():
    assert np.array_equal(x(P), P)
    assert np.all(felt.constant(2.5)(P) == np.float32(2.5))
    assert np.array_equal(felt.constant((1, 2, 3))(P), np.tile(np.float32([1, 2, 3]), (len(P), 1)))


def test_operators_follow_felt():
    p = P.astype(np.float64)
    assert np.allclose((x * x)(P), (p * p).sum(1), rtol=1e-6)           # vector * vector: inner product
    assert np.allclose((2 * x - (1, 1, 1))(P), 2 * p - 1, atol=1e-6)     # scalars scale, tuples are vectors
    assert np.allclose((x / 4)(P), p / 4)
    assert np.allclose((-x)(P), -p)
    r = felt.length(x)
    assert np.allclose((r ** 2)(P), (p * p).sum(1), rtol=1e-5)
    assert np.allclose((1 / (1 + r))(P), 1 / (1 + np.linalg.norm(p, axis=1)), rtol=1e-6)
    v = np.float32([1, 2, 3])
    m = felt.outer(x, x)                                               # m[i][j] = x_i x_j
    assert np.allclose((m @ v)(P), p * (p @ v)[:, None], rtol=1e-5, atol=1e-5)
    assert np.allclose((v @ m)(P), p * (p @ v)[:, None], rtol=1e-5, atol=1e-5)
    assert np.allclose((m @ m)(P), np.einsum("ni,nj->nij", p, p) * (p * p).sum(1)[:, None, None], rtol=1e-4, atol=1e-4)
    with pytest.raises(TypeError):
        x + felt.sphere((0, 0, 0), 1)                                  # vector + scalar
    with pytest.raises(TypeError):
        x @ 2.0


def test_numpy_operands_give_fields():
    f = np.float32([0, 0, 1]) + x                                      # ndarray + field: NumPy defers
    assert isinstance(f, felt.Field)
    assert np.allclose(f(P), P + [0, 0, 1])
    assert isinstance(np.float32(2) * x, felt.Field)
    assert felt.sphere(np.zeros(3), np.array(1.5))((0, 0, 0)) == 1.5     # a 0-d array is a number
    assert felt.sphere([0, 0, 0], np.float64(2))((1, 0, 0)) == 1.0


def test_components_and_rows():
    assert np.array_equal(x[1](P), P[:, 1])
    assert [c.type for c in x] == ["scalar"] * 3                       # iteration stops at index 3
    h = felt.grad(felt.grad(x * x))                                    # 2 I
    assert np.allclose(h[0, 0](P), 2) and np.allclose(h[0, 1](P), 0) and np.allclose(h[2](P), [0, 0, 2])
    with pytest.raises(IndexError):
        x[3]
    with pytest.raises(TypeError):
        felt.sphere((0, 0, 0), 1)[0]
    with pytest.raises(TypeError):
        bool(x * x)


def test_exact_derivatives():
    p = P.astype(np.float64)
    assert np.allclose(felt.grad(x * x)(P), 2 * p, rtol=1e-6)
    s = felt.sphere((0.5, 0, 0), 1)
    q = p - [0.5, 0, 0]
    assert np.allclose(s.gradient(P), -q / np.linalg.norm(q, axis=1)[:, None], atol=1e-5)
    assert np.allclose(felt.div(x)(P), 3)
    assert np.allclose(felt.curl(felt.cross(felt.constant((0, 0, 1)), x))(P), [0, 0, 2], atol=1e-6)
    # Noise: the exact gradient agrees with central differences.
    n = felt.compose(felt.perlin(), 3 * x)
    e = np.float32(1e-3)
    g = n.gradient(P)
    for axis in range(3):
        d = np.zeros(3, np.float32)
        d[axis] = e
        fd = (n(P + d) - n(P - d)) / (2 * e)
        assert np.max(np.abs(fd - g[:, axis])) < 0.02


def test_compose_and_advect():
    s = felt.sphere((0, 0, 0), 1)
    p = P.astype(np.float64)
    assert np.allclose(felt.compose(s, 2 * x)(P), 1 - 2 * np.linalg.norm(p, axis=1), atol=1e-5)
    u = felt.constant((1, 0, 0))
    assert np.allclose(felt.advect(s, u, 0.5)(P), 1 - np.linalg.norm(p - [0.5, 0, 0], axis=1), atol=1e-5)


def test_evaluation_shapes_and_inputs():
    s, g, h = felt.sphere((0, 0, 0), 1), felt.grad(x * x), felt.grad(felt.grad(x * x))
    assert s(P).shape == (1000,) and s(P).dtype == np.float32
    assert g(P).shape == (1000, 3) and h(P).shape == (1000, 3, 3)
    grid = P[:600].reshape(20, 30, 3)
    assert s(grid).shape == (20, 30) and np.array_equal(s(grid).ravel(), s(P[:600]))
    assert isinstance(s((0.5, 0, 0)), float) and s((0.5, 0, 0)) == 0.5
    assert g((1, 2, 3)).shape == (3,)
    assert np.array_equal(s(P.astype(np.float64)), s(P))              # float64 converts
    strided = P[::3]
    assert np.array_equal(s(strided), s(np.ascontiguousarray(strided)))
    assert np.array_equal(s(P.tolist()), s(P))
    assert s(np.zeros((0, 3), np.float32)).shape == (0,)
    with pytest.raises(ValueError, match=r"\(N, 3\).*shape \(10, 2\)"):
        s(np.zeros((10, 2)))
    with pytest.raises(ValueError):
        s("points")


def test_evaluation_matches_the_interpreter_to_the_bit():
    f = felt.fractalsum(felt.perlin(), 4, 1.5, 2.0, 0.5) * felt.sphere((0, 0, 0), 1.5)
    values = f(P[:50])
    for i in range(50):
        assert felt.evaluate(f, P[i]) == values[i]
    script = felt.run_source("param scalarfield f = 0; param vector p = (0, 0, 0); float v = evaluate(f, p);",
                             params={"f": f, "p": tuple(P[3])})
    assert script["v"] == values[3]


def test_bounds_hold():
    f = felt.sphere((0.2, 0, 0), 1) + 0.3 * felt.abs(felt.compose(felt.perlin(), 4 * x))
    lo = rng.uniform(-2, 1.5, size=(200, 3)).astype(np.float32)
    hi = lo + rng.uniform(0.01, 0.5, size=(200, 3)).astype(np.float32)
    lower, upper = f.bounds(lo, hi)
    assert lower.shape == (200,)
    for b in range(200):
        pts = lo[b] + (hi[b] - lo[b]) * rng.uniform(size=(200, 3)).astype(np.float32)
        v = f(pts)
        assert np.all(v >= lower[b]) and np.all(v <= upper[b])
    assert felt.constant(3.0).bounds((0, 0, 0), (1, 1, 1)) == (3.0, 3.0)
    vl, vh = x.bounds((0, 1, 2), (1, 2, 3))
    assert np.array_equal(vl, [0, 1, 2]) and np.array_equal(vh, [1, 2, 3])
    nan_lo, nan_hi = felt.sqrt(x[0]).bounds((-1, 0, 0), (1, 1, 1))   # sqrt(-1) is NaN: no guarantee
    assert np.isnan(nan_lo) and np.isnan(nan_hi)
    with pytest.raises(ValueError):
        f.bounds((1, 1, 1), (0, 0, 0))
