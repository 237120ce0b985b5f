// felt.Shape and felt.Particles to and from NumPy, and the Camera and Light values.
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <string>

#include "geom/mesh.h"
#include "particles/particle_set.h"
#include "render/camera.h"
#include "render/render_settings.h"
#include "util/error.h"
#include "values.h"

namespace felt::python {

namespace {

using Floats = py::array_t<float, py::array::c_style | py::array::forcecast>;

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::vector<Vec3> vectors_from(py::handle obj, const std::string& what) {
  const Floats a = Floats::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(what + ": expected an array of shape (N, 3); got " +
                          (a ? "shape " + shape_of(a) : std::string("no array")));
  std::vector<Vec3> out(size_t(a.shape(0)));
  const float* p = a.data();
  for (size_t i = 0; i < out.size(); ++i) out[i] = Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
  return out;
}

std::vector<float> floats_from(py::handle obj, size_t n, const std::string& what) {
  const Floats a = Floats::ensure(obj);
  if (!a || a.ndim() != 1 || size_t(a.shape(0)) != n)
    throw py::value_error(what + ": expected an array of shape (" + std::to_string(n) + ",); got " +
                          (a ? "shape " + shape_of(a) : std::string("no array")));
  return std::vector<float>(a.data(), a.data() + n);
}

py::array_t<float> vectors_to(const std::vector<Vec3>& v) {
  py::array_t<float> out({py::ssize_t(v.size()), py::ssize_t(3)});
  std::memcpy(out.mutable_data(), v.data(), v.size() * sizeof(Vec3));
  return out;
}

py::array_t<float> floats_to(const std::vector<float>& v) {
  py::array_t<float> out(py::ssize_t(v.size()));
  std::memcpy(out.mutable_data(), v.data(), v.size() * sizeof(float));
  return out;
}

std::shared_ptr<Mesh> make_shape(py::handle vertices, py::handle triangles, py::dict attributes) {
  auto mesh = std::make_shared<Mesh>();
  mesh->vertices = vectors_from(vertices, "Shape vertices");
  // As the .obj and .ply readers: a NaN or infinite vertex would give NaN areas and an
  // all-outside level set far from where the error was made.
  for (size_t i = 0; i < mesh->vertices.size(); ++i) {
    const Vec3& v = mesh->vertices[i];
    if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)))
      throw py::value_error("Shape vertices: vertex " + std::to_string(i) + " has a coordinate that is not finite");
  }
  const auto t = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(triangles);
  if (!t || t.ndim() != 2 || t.shape(1) != 3)
    throw py::value_error("Shape triangles: expected an array of shape (M, 3) of vertex indices; got " +
                          (t ? "shape " + shape_of(t) : std::string("no array")));
  const int64_t nv = int64_t(mesh->vertices.size());
  mesh->triangles.resize(size_t(t.shape(0)));
  for (size_t i = 0; i < mesh->triangles.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      const int64_t v = t.data()[3 * i + size_t(c)];
      if (v < 0 || v >= nv)
        throw py::value_error("Shape triangles: triangle " + std::to_string(i) + " names vertex " + std::to_string(v) +
                              " of " + std::to_string(nv));
      mesh->triangles[i][size_t(c)] = uint32_t(v);
    }
  for (const auto& [name, values] : attributes)
    mesh->attributes[name.cast<std::string>()] =
        floats_from(values, mesh->vertices.size(), "Shape attribute '" + name.cast<std::string>() + "'");
  return mesh;
}

std::shared_ptr<ParticleSet> make_particles(py::handle positions, py::dict scalars, py::dict vectors) {
  auto p = std::make_shared<ParticleSet>();
  p->positions = vectors_from(positions, "Particles positions");
  try {
    for (const auto& [name, values] : scalars)
      p->set_scalar(name.cast<std::string>(),
                    floats_from(values, p->count(), "Particles scalar '" + name.cast<std::string>() + "'"));
    for (const auto& [name, values] : vectors)
      p->set_vector(name.cast<std::string>(),
                    vectors_from(values, "Particles vector '" + name.cast<std::string>() + "'"));
    p->validate();
  } catch (const Error& e) { throw py::value_error(e.what()); }
  return p;
}

}  // namespace

void bind_scene(py::module_& m) {
  py::class_<Mesh, std::shared_ptr<Mesh>> s(m, "Shape", R"doc(A triangle mesh with per-vertex scalar attributes.

Shape(vertices (N, 3), triangles (M, 3) of vertex indices, counter-clockwise seen from
outside, attributes={name: (N,) array}). felt.readshape and the level-set builtins make
them too; .vertices, .triangles and .attributes are NumPy copies.)doc");
  s.def(py::init(&make_shape), py::arg("vertices"), py::arg("triangles"), py::arg("attributes") = py::dict());
  s.def_property_readonly("vertices", [](const Mesh& x) { return vectors_to(x.vertices); });
  s.def_property_readonly("triangles", [](const Mesh& x) {
    py::array_t<uint32_t> out({py::ssize_t(x.triangles.size()), py::ssize_t(3)});
    std::memcpy(out.mutable_data(), x.triangles.data(), x.triangles.size() * sizeof(x.triangles[0]));
    return out;
  });
  s.def_property_readonly("attributes", [](const Mesh& x) {
    py::dict d;
    for (const auto& [name, v] : x.attributes) d[py::str(name)] = floats_to(v);
    return d;
  });
  s.def_property_readonly("vertex_count", [](const Mesh& x) { return x.vertices.size(); });
  s.def_property_readonly("triangle_count", [](const Mesh& x) { return x.triangles.size(); });
  s.def("area", &Mesh::area);
  s.def("volume", &Mesh::volume, "the volume enclosed (positive for outward-facing triangles)");
  s.def("is_closed", &Mesh::is_closed);
  s.def("__repr__", [](const Mesh& x) {
    return "<felt.Shape " + std::to_string(x.vertices.size()) + " vertices, " + std::to_string(x.triangles.size()) +
           " triangles>";
  });

  py::class_<ParticleSet, std::shared_ptr<ParticleSet>> p(
      m, "Particles", R"doc(Particles: positions with named scalar and vector attributes.

Particles(positions (N, 3), scalars={name: (N,)}, vectors={name: (N, 3)}). felt.readparticles,
felt.scatterparticles and felt.wispchildren make them too; the properties are NumPy copies.)doc");
  p.def(py::init(&make_particles), py::arg("positions"), py::arg("scalars") = py::dict(),
        py::arg("vectors") = py::dict());
  p.def_property_readonly("positions", [](const ParticleSet& x) { return vectors_to(x.positions); });
  p.def_property_readonly("scalars", [](const ParticleSet& x) {
    py::dict d;
    for (const auto& [name, v] : x.scalars) d[py::str(name)] = floats_to(v);
    return d;
  });
  p.def_property_readonly("vectors", [](const ParticleSet& x) {
    py::dict d;
    for (const auto& [name, v] : x.vectors) d[py::str(name)] = vectors_to(v);
    return d;
  });
  p.def("__len__", &ParticleSet::count);
  p.def("__repr__", [](const ParticleSet& x) { return "<felt.Particles " + x.describe() + ">"; });

  py::class_<Camera> c(m, "Camera", "A camera: make one with felt.camera(...) or felt.orthocamera(...)");
  c.def_property_readonly("width", &Camera::width);
  c.def_property_readonly("height", &Camera::height);
  c.def("resized", &Camera::resized, py::arg("width"), py::arg("height"), "the same view at another image size");
  c.def("__repr__", [](const Camera& x) {
    return "<felt.Camera " + std::to_string(x.width()) + "x" + std::to_string(x.height()) + ">";
  });

  py::class_<Light> l(m, "Light", "A light: make one with felt.pointlight(...) or felt.directionallight(...)");
  l.def_property_readonly("kind",
                          [](const Light& x) { return x.kind == Light::Kind::Point ? "point" : "directional"; });
  l.def_property_readonly("position",
                          [](const Light& x) { return py::make_tuple(x.position.x, x.position.y, x.position.z); });
  l.def_property_readonly("direction",
                          [](const Light& x) { return py::make_tuple(x.direction.x, x.direction.y, x.direction.z); });
  l.def_property_readonly("color", [](const Light& x) { return py::make_tuple(x.color.x, x.color.y, x.color.z); });
  l.def("__repr__", [](const Light& x) {
    return std::string("<felt.Light ") + (x.kind == Light::Kind::Point ? "point" : "directional") + ">";
  });
}

}  // namespace felt::python
