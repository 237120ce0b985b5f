"""Shapes and particles to and from NumPy, level sets, renders as arrays."""

import os

import numpy as np
import pytest

import felt

# A unit cube, triangles counter-clockwise seen from outside.
CUBE_V = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], np.float32)
CUBE_T = np.array([[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
                   [2, 3, 7], [2, 7, 6], [1, 2, 6], [1, 6, 5], [0, 4, 7], [0, 7, 3]])


def test_shapes_from_numpy():
    cube = felt.Shape(CUBE_V, CUBE_T, {"heat": CUBE_V[:, 2] * 2})
    assert cube.vertex_count == 8 and cube.triangle_count == 12
    assert cube.is_closed() and abs(cube.volume() - 1) < 1e-6 and abs(cube.area() - 6) < 1e-6
    assert felt.volume(cube) == pytest.approx(1.0) and felt.vertexcount(cube) == 8
    assert np.array_equal(cube.vertices, CUBE_V) and np.array_equal(cube.triangles, CUBE_T)
    assert np.array_equal(cube.attributes["heat"], CUBE_V[:, 2] * 2)
    felt.writeshape(cube, "cube.ply")
    back = felt.readshape("cube.ply")
    assert np.array_equal(back.vertices, CUBE_V) and np.array_equal(back.triangles, CUBE_T)
    assert np.array_equal(back.attributes["heat"], cube.attributes["heat"])
    with pytest.raises(ValueError, match="names vertex 8 of 8"):
        felt.Shape(CUBE_V, CUBE_T + 1)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        felt.Shape(CUBE_V[:, :2], CUBE_T)
    with pytest.raises(ValueError, match=r"shape \(8,\)"):
        felt.Shape(CUBE_V, CUBE_T, {"heat": np.zeros(7)})


def test_mesh_level_set():
    cube = felt.Shape(CUBE_V, CUBE_T)
    d = felt.Domain((-0.5, -0.5, -0.5), (2, 2, 2), cell_size=0.05)
    ls = felt.meshlevelset(cube, d, 12)                                 # a band of 12 cells reaches the middle
    # Positive inside: the distance to a face; the middle is a ridge of the distance,
    # interpolated from cell centres half a cell (0.025) away.
    assert abs(ls((0.5, 0.5, 0.5)) - 0.5) <= 0.026 and abs(ls((0.5, 0.5, 0.2)) - 0.2) < 1e-3
    assert ls((1.3, 0.5, 0.5)) < 0
    surface = felt.ls2shape(ls, d)
    assert surface.is_closed() and abs(surface.volume() - 1) < 0.02


def test_particles_from_numpy():
    rng = np.random.default_rng(3)
    pos = rng.uniform(-1, 1, (500, 3)).astype(np.float32)
    p = felt.Particles(pos, scalars={"radius": np.full(500, 0.2, np.float32), "density": rng.uniform(size=500)},
                       vectors={"v": rng.standard_normal((500, 3))})
    assert len(p) == 500 and felt.count(p) == 500
    assert np.array_equal(p.positions, pos) and np.array_equal(felt.positions(p), pos)
    assert p.vectors["v"].shape == (500, 3)
    felt.writeparticles(p, "p.ply")
    back = felt.readparticles("p.ply")
    assert np.array_equal(back.positions, pos)
    assert np.array_equal(back.scalars["density"], p.scalars["density"]) and np.array_equal(back.vectors["v"], p.vectors["v"])
    one = felt.Particles(np.zeros((1, 3)), scalars={"radius": [0.5], "density": [2.0]})
    f = felt.particlefield(one)
    assert f((0, 0, 0)) == 2.0 and f((0.6, 0, 0)) == 0.0                 # peak a_p, compact support
    assert abs(f((0.25, 0, 0)) - 2 * (1 - 0.25) ** 3) < 1e-6
    with pytest.raises(ValueError):
        felt.Particles(pos, scalars={"radius": np.zeros(3)})


def test_render_returns_the_image():
    cam = felt.camera((0, 0, 4), (0, 0, 0), (0, 1, 0), 40, 32, 24)
    assert (cam.width, cam.height) == (32, 24)
    density = 5 * felt.mask(felt.sphere((0, 0, 0), 1))
    bounds = felt.Domain((-1.2, -1.2, -1.2), (2.4, 2.4, 2.4), cell_size=0.1)
    sun = felt.directionallight((0, -1, -1), (1, 1, 1))
    img = felt.render(cam, density, bounds, light=sun, step=0.05)
    assert img.shape == (24, 32, 4) and img.dtype == np.float32
    assert img[12, 16, 3] > 0.99 and img[0, 0, 3] == 0                  # opaque middle, empty corner
    assert np.all(img[..., 3] <= 1) and np.all(img[..., :3] >= 0)
    again = felt.render(cam, density, bounds, "sphere.exr", light=sun, step=0.05)
    assert os.path.getsize("sphere.exr") > 0 and np.array_equal(img, again)
    with pytest.raises(felt.Error):
        felt.render(cam, density, bounds, "sphere.tiff")


def test_volpath_renders_multiple_scattering_brighter_than_one():
    # The same white ball under a sun, volpath with one scattering and with many: more
    # scatterings only add light, and the opaque middle is opaque either way.
    cam = felt.camera((0, 0, 4), (0, 0, 0), (0, 1, 0), 40, 16, 12)
    density = 5 * felt.mask(felt.sphere((0, 0, 0), 1))
    bounds = felt.Domain((-1.2, -1.2, -1.2), (2.4, 2.4, 2.4), cell_size=0.1)
    sun = felt.directionallight((0, -1, -1), (1, 1, 1))
    once, _ = felt.render(cam, density, bounds, light=sun, step=0.05, integrator="volpath", spp=16, maxdepth=1)
    many, aovs = felt.render(cam, density, bounds, light=sun, step=0.05, integrator="volpath", spp=16, maxdepth=64)
    assert once.shape == (12, 16, 4) and once[6, 8, 3] > 0.9
    assert many[..., :3].sum() > 1.5 * once[..., :3].sum()
    # The AOVs: white albedo where the ball scattered, the camera 3 from its near side,
    # transmittance 1 - alpha, every pixel its 16 paths.
    assert set(aovs) == {"albedo", "depth", "transmittance", "variance", "samples"}
    assert aovs["albedo"].shape == (12, 16, 3) and aovs["depth"].shape == (12, 16, 1)
    assert abs(aovs["albedo"][6, 8, 0] - 1) < 1e-6 and 3.0 < aovs["depth"][6, 8, 0] < 3.2
    assert np.allclose(aovs["transmittance"][..., 0], 1 - many[..., 3], atol=1e-6)
    assert np.all(aovs["samples"] == 16) and np.all(aovs["variance"] >= 0)
    with pytest.raises(felt.Error):
        felt.render(cam, density, bounds, light=sun, integrator="pathtracer")
