"""Python values follow the parameter's type: [a, b, c] is a vector where a vector is
wanted and a three-element array where an array is, for every builtin and library
function taking an array (the coverage test below keeps that list complete)."""

import numpy as np
import pytest

import felt

POINTS = np.array([[0.1, 0.2, 0.3], [0.9, -0.4, 0.2], [0.0, 0.0, 0.0], [0.5, 0.5, 0.5]], np.float32)
X = felt.identity()
BASE = felt.sphere((0, 0, 0), 0.8)
LAYERS = [0.1 * felt.compose(felt.perlin(), 4 * X), 0.05 * felt.compose(felt.perlin(), 8 * X), 0.02 * felt.compose(felt.perlin(), 16 * X)]
BOX = felt.Domain((-1, -1, -1), (2, 2, 2), cells=(4, 4, 4))


def three_particles():
    return felt.particles([(0, 0, 0), (1, 0, 0), (0, 1, 0)])


def script_value(source, name, **globals_):
    """`name` as a FELT script computes it, from the same Python values as globals."""
    return felt.run_source(source, globals=globals_)[name]


def test_filter_keeps_by_a_three_element_list():
    p = three_particles()
    kept = felt.filter(p, [1, -1, 1])
    assert felt.count(kept) == 2
    assert np.array_equal(felt.positions(kept), [[0, 0, 0], [0, 1, 0]])
    assert felt.count(felt.filter(p, [-0.5, 2.0, -1.0])) == 1


def test_knifecut_with_three_knives_matches_the_script():
    knives = [X[0], X[1], X[2]]
    pieces = felt.knifecut(BASE, knives, BOX)
    expected = script_value("scalarfield[] p = knifecut(l0, k, d);", "p", l0=BASE, k=knives, d=BOX)
    assert len(pieces) == len(expected) == 8
    for a, b in zip(pieces, expected):
        assert np.array_equal(a(POINTS), b(POINTS))


def test_particles_from_three_positions_are_three_particles():
    p = felt.particles([(0, 0, 0), (1, 0, 0), (0, 1, 0)])  # also a 3x3 matrix
    assert felt.count(p) == 3
    assert np.array_equal(felt.positions(p), [[0, 0, 0], [1, 0, 0], [0, 1, 0]])


def test_render_takes_three_lights():
    cam = felt.camera((0, 0, 4), (0, 0, 0), width=12, height=10)
    density = felt.clamp(BASE, 0, 1)
    bounds = felt.Domain((-1, -1, -1), (2, 2, 2), cell_size=0.25)
    light = felt.pointlight((2, 2, 2), (1, 1, 1))
    three = felt.render(cam, density, bounds, lights=[light, light, light], step=0.1)
    tripled = felt.render(cam, density, bounds, lights=[felt.pointlight((2, 2, 2), (3, 3, 3))], step=0.1)
    assert three[..., 0].max() > 0.01
    assert np.allclose(three, tripled, rtol=1e-5, atol=1e-6)


def test_setattribute_gives_each_of_three_particles_its_value():
    p = three_particles()
    radius = felt.scalarattribute(felt.setattribute(p, "radius", [0.1, 0.2, 0.3]), "radius")
    assert np.array_equal(radius, np.array([0.1, 0.2, 0.3], np.float32))
    v = [(1, 2, 3), (4, 5, 6), (7, 8, 9)]  # also a matrix
    assert np.array_equal(felt.vectorattribute(felt.setattribute(p, "v", v), "v"), v)
    assert np.array_equal(felt.scalarattribute(felt.setattribute(p, "id", [1, 2, 3]), "id"), [1, 2, 3])
    # Where a float[] and a vector both fit, three numbers are the float[] (exact, against
    # a vector's promotion to a field): one vector for all is felt.constant's.
    two = felt.particles([(0, 0, 0)] * 2)
    for numbers in ((1.0, 2.0, 3.0), (1, 2, 3)):
        with pytest.raises(felt.Error, match="attribute 'v' has 3 values for 2 particles"):
            felt.setattribute(two, "v", numbers)
    one_for_all = felt.setattribute(two, "v", felt.constant((1.0, 2.0, 3.0)))
    assert np.array_equal(felt.vectorattribute(one_for_all, "v"), [[1, 2, 3], [1, 2, 3]])


def test_size_of_three_elements():
    assert felt.size([1, 2, 3]) == 3
    assert felt.size([0.5, 1.5, 2.5]) == 3
    assert felt.size(LAYERS) == 3


def test_library_functions_take_three_layers():
    cloud = felt.cumulo(BASE, LAYERS, 2)
    expected = script_value("scalarfield c = cumulo(b, L, 2);", "c", b=BASE, L=LAYERS)
    assert np.array_equal(cloud(POINTS), expected(POINTS))
    # Numbers promote to constant layers where scalarfield[] is wanted.
    constant = felt.cumulo(BASE, [0.1, 0.05, 0.02], 2)
    expected = script_value("scalarfield[] L; L[0] = 0.1; L[1] = 0.05; L[2] = 0.02; scalarfield c = cumulo(b, L, 2);",
                            "c", b=BASE)
    assert np.array_equal(constant(POINTS), expected(POINTS))
    doms = [BOX, BOX, BOX]
    gridded = felt.cumulo(BASE, LAYERS, 2, doms)
    expected = script_value("scalarfield c = cumulo(b, L, 2, D);", "c", b=BASE, L=LAYERS, D=doms)
    assert np.array_equal(gridded(POINTS), expected(POINTS))
    solid = felt.cumulo(BASE, LAYERS, 2, doms, 0.5, 0.1)
    expected = script_value("scalarfield c = cumulo(b, L, 2, D, 0.5, 0.1);", "c", b=BASE, L=LAYERS, D=doms)
    assert np.array_equal(solid(POINTS), expected(POINTS))
    cleared = felt.clearlayers(LAYERS, 2.0, 0.1)
    expected = script_value("scalarfield[] c = clearlayers(L, 2.0, 0.1);", "c", L=LAYERS)
    assert len(cleared) == 3 and all(np.array_equal(a(POINTS), b(POINTS)) for a, b in zip(cleared, expected))
    assert felt.cumuloreach(LAYERS) == script_value("float r = cumuloreach(L);", "r", L=LAYERS) > 0
    # An empty list takes the parameter's array type.
    assert np.array_equal(felt.cumulo(BASE, [], 2)(POINTS), BASE(POINTS)) and felt.cumuloreach([]) == 0
    layers = felt.NoiseLayers(3, 0.3, 2.0, 2.0, 0.5)  # the README's set-up, numbers for fields
    assert len(layers) == 3
    assert np.array_equal(felt.cumulo(BASE, layers, 4)(POINTS),
                          script_value("scalarfield c = cumulo(b, NoiseLayers(3, 0.3, 2.0, 2.0, 0.5), 4);", "c",
                                       b=BASE)(POINTS))


def test_params_take_three_elements_by_their_declared_type():
    source = """
particles p = scatterparticles(domain((0, 0, 0), (1, 1, 1), (0, 0, 0), 1, 1, 1), 2, 0);
param float[] r = scalarattribute(setattribute(p, "r", 1.0), "r");
param scalarfield[] s = NoiseLayers(2, 0.3, 2.0, 2.0, 0.5);
param vector[] v = positions(p);
param vector w = (0, 0, 0);
int n = size(s);
"""
    got = felt.run_source(source, params={"r": [1, 2, 3], "s": [1.0, 2.0, 3.0], "v": [[1, 2, 3], [4, 5, 6], [7, 8, 9]],
                                          "w": [1, 2, 3]})
    assert np.array_equal(got["r"], [1, 2, 3]) and got["n"] == 3
    assert [float(f(POINTS[:1])[0]) for f in got["s"]] == [1.0, 2.0, 3.0]
    assert np.array_equal(got["v"], [[1, 2, 3], [4, 5, 6], [7, 8, 9]]) and got["w"] == (1, 2, 3)
    with pytest.raises(felt.ScriptError, match="'r' is a float\\[\\] param; the value given is a string"):
        felt.run_source(source, params={"r": "three"})


def test_every_function_taking_an_array_is_covered():
    """A builtin or library function gaining an array parameter needs a case above."""
    covered = {"filter", "knifecut", "particles", "render", "setattribute", "size", "cumulo", "clearlayers",
               "cumuloreach"}
    taking = {name for name, _, overloads in felt._felt.registry()
              for _, params, _ in overloads if any(t.endswith("[]") for _, t, _ in params)}
    taking |= {name for name, signature, _ in felt._felt.library() if "[]" in signature.split("(", 1)[1]}
    assert taking == covered


def test_three_scalar_fields_make_a_vectorfield():
    v = felt.vectorfield(X[1], X[0], 2.0)
    assert v.type == "vector"
    assert np.array_equal(v(POINTS), np.stack([POINTS[:, 1], POINTS[:, 0], np.full(4, 2, np.float32)], axis=1))
    m = felt.matrixfield(X, (1, 2, 3), v)
    assert m.type == "matrix"
    assert np.array_equal(m(POINTS)[:, 0, :], POINTS) and np.array_equal(m(POINTS)[:, 1, 1], np.full(4, 2))
    with pytest.raises(TypeError, match="vectorfield: argument 2 must be a scalar field or a number, got a vector"):
        felt.vectorfield(X[0], X, 1.0)
    with pytest.raises(TypeError, match="argument 3 .* got a Python str"):
        felt.vectorfield(1.0, 2.0, "z")


def test_cache_repr_names_its_storage():
    c = felt.scalarcache(BOX)
    felt.cachewrite(c, BASE)
    assert repr(c) == "<felt.Cache scalar over 4x4x4 cells of (0.5, 0.5, 0.5), dense, 256 bytes>"
