// felt.Domain and felt.Cache, and grids as NumPy arrays: sample, cache_from_array.
#include <pybind11/stl.h>

#include "grid/cache.h"
#include "unlocked.h"
#include "util/error.h"
#include "values.h"

namespace felt::python {

namespace {

Vec3 vec(const std::array<float, 3>& a) { return Vec3(a[0], a[1], a[2]); }

// A number for all three axes (or components), or three; a TypeError naming `what`.
Vec3 one_or_three(py::handle obj, const char* what) {
  try {
    if (py::isinstance<py::sequence>(obj) || py::isinstance<py::array>(obj))
      return vec(obj.cast<std::array<float, 3>>());
    return Vec3(obj.cast<float>());
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(what) + " must be a number or three numbers, got " + std::string(py::repr(obj)));
  }
}

// Three whole numbers (Python ints or NumPy integers, not 1.5); a TypeError naming `what`.
std::array<int64_t, 3> three_counts(py::handle obj, const char* what) {
  std::array<int64_t, 3> n{};
  bool ok = py::isinstance<py::sequence>(obj) && !py::isinstance<py::str>(obj) && py::len(obj) == 3;
  for (size_t i = 0; ok && i < 3; ++i) {
    const py::object e = py::reinterpret_borrow<py::sequence>(obj)[i];
    int overflow = 0;
    ok = PyIndex_Check(e.ptr()) && !PyBool_Check(e.ptr());
    if (ok) {
      const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(e.ptr()));
      n[i] = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
      ok = !overflow;
    }
  }
  if (!ok) throw py::type_error(std::string(what) + " must be three whole numbers, got " + std::string(py::repr(obj)));
  return n;
}
py::tuple arr(const Vec3& v) { return py::make_tuple(v.x, v.y, v.z); }

Domain make_domain(const std::array<float, 3>& origin, const std::array<float, 3>& lengths,
                   const std::array<float, 3>& orientation, py::object cell_size, py::object cells) {
  if (!cells.is_none()) {
    if (!cell_size.is_none()) throw py::value_error("Domain: give cell_size or cells, not both");
    const auto n = three_counts(cells, "Domain: cells");
    for (int64_t c : n)
      if (c < 1) throw py::value_error("Domain: cells must be at least 1 along each axis");
    return Domain::with_cells(vec(origin), vec(lengths), vec(orientation), n);
  }
  if (cell_size.is_none()) throw py::value_error("Domain: give cell_size (a number or three) or cells (three counts)");
  return Domain(vec(origin), vec(lengths), vec(orientation), one_or_three(cell_size, "Domain: cell_size"));
}

// The cell centres, [i, j, k] -> (x, y, z).
py::array_t<float> centres(const Domain& d) {
  const auto n = d.cells();
  py::array_t<float> out({py::ssize_t(n[0]), py::ssize_t(n[1]), py::ssize_t(n[2]), py::ssize_t(3)});
  auto o = out.mutable_unchecked<4>();
  for (int64_t i = 0; i < n[0]; ++i)
    for (int64_t j = 0; j < n[1]; ++j)
      for (int64_t k = 0; k < n[2]; ++k) {
        const Vec3 c = d.cell_center(i, j, k);
        o(i, j, k, 0) = c.x;
        o(i, j, k, 1) = c.y;
        o(i, j, k, 2) = c.z;
      }
  return out;
}

// A grid over `domain` from an array [i, j, k] (or [i, j, k, c] for vectors). Shared,
// not copied, when it is float32 laid out as FELT stores grids (x fastest: NumPy's
// order='F' for scalars, or a transposed C array of shape (nz, ny, nx, 3) for vectors);
// copied otherwise. A shared array is made read-only, as the grid assumes.
GridRef grid_from_array(py::array a, const Domain& domain, Vec3 background) {
  const auto n = domain.cells();
  const bool vector = a.ndim() == 4;
  if (!(a.ndim() == 3 || (vector && a.shape(3) == 3)) || a.shape(0) != n[0] || a.shape(1) != n[1] ||
      a.shape(2) != n[2]) {
    std::string got = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) got += (d ? ", " : "") + std::to_string(a.shape(d));
    throw py::value_error("cache_from_array: expected shape (" + std::to_string(n[0]) + ", " + std::to_string(n[1]) +
                          ", " + std::to_string(n[2]) + ") or (" + std::to_string(n[0]) + ", " + std::to_string(n[1]) +
                          ", " + std::to_string(n[2]) + ", 3) for the domain's cells; got " + got + ")");
  }
  const int nc = vector ? 3 : 1;
  const py::ssize_t f = sizeof(float);
  const py::ssize_t expect[4] = {nc * f, nc * f * a.shape(0), nc * f * a.shape(0) * a.shape(1), f};
  bool shared = a.dtype().is(py::dtype::of<float>()) && (a.flags() & py::detail::npy_api::NPY_ARRAY_ALIGNED_);
  for (py::ssize_t d = 0; d < a.ndim() && shared; ++d) shared = a.shape(d) == 1 || a.strides(d) == expect[d];
  if (shared) {
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return std::make_shared<GridData>(domain, nc, background, static_cast<const float*>(a.data()), keep_alive(a));
  }
  auto grid = std::make_shared<GridData>(domain, nc, background, GridData::Unset{});
  // Copy through a NumPy view of the grid's own memory in FELT's layout.
  const std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
  std::vector<py::ssize_t> strides(expect, expect + a.ndim());
  py::capsule unowned(grid->mutable_data(), [](void*) {});  // the grid owns the memory
  py::array target(py::dtype::of<float>(), shape, strides, grid->mutable_data(), unowned);
  py::module_::import("numpy").attr("copyto")(target, a, "same_kind");
  return grid;
}

}  // namespace

void bind_grids(py::module_& m) {
  py::class_<Domain> d(m, "Domain", R"doc(An oriented box with a grid of cells (ch. 1.2).

Domain(origin, lengths, orientation=(0, 0, 0), cell_size=h or cells=(nx, ny, nz)):
origin is a corner, lengths run along the box's own axes, orientation is a rotation
vector (axis * angle in radians). Samples live at cell centres.)doc");
  d.def(py::init(&make_domain), py::arg("origin"), py::arg("lengths"),
        py::arg("orientation") = std::array<float, 3>{0, 0, 0}, py::arg("cell_size") = py::none(),
        py::arg("cells") = py::none());
  d.def_property_readonly("origin", [](const Domain& x) { return arr(x.origin()); });
  d.def_property_readonly("lengths", [](const Domain& x) { return arr(x.lengths()); });
  d.def_property_readonly("orientation", [](const Domain& x) { return arr(x.orientation()); });
  d.def_property_readonly("cell_size", [](const Domain& x) { return arr(x.cell_size()); });
  d.def_property_readonly(
      "cells", [](const Domain& x) { return py::make_tuple(x.cells()[0], x.cells()[1], x.cells()[2]); },
      "cells per axis (nx, ny, nz)");
  d.def_property_readonly("cell_count", &Domain::cell_count);
  d.def("centres", &centres, "the cell centres as an array [i, j, k] -> (x, y, z), shape (nx, ny, nz, 3)");
  d.def(
      "contains", [](const Domain& x, const std::array<float, 3>& p) { return x.contains(vec(p)); }, py::arg("point"));
  d.def("__repr__", [](const Domain& x) { return "<felt.Domain " + x.describe() + ">"; });

  py::class_<Cache, std::shared_ptr<Cache>> c(
      m, "Cache", R"doc(A grid a field is sampled into (cachewrite) and read back from (cacheread).

Make one with felt.scalarcache(domain) / felt.vectorcache(domain), from a file with
felt.readcache, or from a NumPy array with felt.cache_from_array. Its contents are
immutable snapshots: c.array() is a read-only view of them, without a copy (a copy
when the cache is sparse).)doc");
  c.def_property_readonly("domain", &Cache::domain);
  c.def_property_readonly("type", [](const Cache& x) { return x.type() == FieldType::Scalar ? "scalar" : "vector"; });
  c.def_property_readonly("background", [](const Cache& x) -> py::object {
    if (x.type() == FieldType::Scalar) return py::float_(x.background().x);
    return py::make_tuple(x.background().x, x.background().y, x.background().z);
  });
  c.def(
      "array", [](const Cache& x) { return grid_array(x.grid()); },
      "the values as a read-only NumPy view [i, j, k] (vector caches [i, j, k, c]), without a copy; it keeps "
      "these values even after the cache is written again");
  c.def(
      "write",
      [](Cache& x, const PyField& f) {
        const Unlocked unlocked;
        x.write(f.field);
      },
      py::arg("field"), "cachewrite: sample the field at every cell centre, on all cores");
  c.def(
      "read",
      [](const Cache& x, const std::string& interpolation) {
        return PyField{x.read(lang::interpolation_named(interpolation)), nullptr};
      },
      py::arg("interpolation") = "linear", "cacheread: the field interpolating the cache (\"linear\" or \"cubic\")");
  c.def("__repr__", [](const Cache& x) {
    return std::string("<felt.Cache ") + (x.type() == FieldType::Scalar ? "scalar" : "vector") + " over " +
           x.domain().describe() + ", " + x.grid()->describe_storage() + ">";
  });

  m.def(
      "cache_from_array",
      [](py::array a, const Domain& domain, py::object background, const std::string& outside) {
        const Outside out = lang::outside_named(outside);
        const Vec3 bg = background.is_none() ? Vec3(0.0f) : one_or_three(background, "cache_from_array: background");
        auto grid = std::const_pointer_cast<GridData>(grid_from_array(a, domain, bg));
        grid->set_outside(out);
        return std::make_shared<Cache>(GridRef(grid));
      },
      py::arg("array"), py::arg("domain"), py::arg("background") = py::none(), py::arg("outside") = "background",
      R"doc(A cache over `domain` holding `array` [i, j, k] (scalars) or [i, j, k, c] (vectors).

The array's memory is shared, not copied, when it is float32 in FELT's layout (x
fastest: np.zeros((nx, ny, nz), np.float32, order="F"); for vectors the transpose of a
C array of shape (nz, ny, nx, 3)); it is then made read-only. Other arrays are copied.)doc");
  m.def(
      "sample",
      [](const PyField& f, const Domain& domain) {
        GridRef grid;
        {
          const Unlocked unlocked;
          grid = sample_to_grid(f.field, domain);
        }
        return grid_array(grid);
      },
      py::arg("field"), py::arg("domain"),
      "the field at every cell centre of the domain, as an array [i, j, k] (vectors [i, j, k, c]), on all cores");
}

}  // namespace felt::python
