// felt.Field: the algebra as Python operators, and evaluation into NumPy arrays.
#include <pybind11/stl.h>

#include <array>
#include <chrono>
#include <cstring>

#include "field/eval_interval.h"
#include "field/evaluate.h"
#include "field/evaluator.h"
#include "unlocked.h"
#include "util/error.h"
#include "util/parallel.h"
#include "values.h"

namespace felt::python {

namespace {

using Points = py::array_t<float, py::array::c_style | py::array::forcecast>;

std::vector<py::ssize_t> value_shape(FieldType t) {
  if (t == FieldType::Vector) return {3};
  if (t == FieldType::Matrix) return {3, 3};
  return {};
}

// The leading dimensions of points of shape (..., 3), then the value's shape.
std::vector<py::ssize_t> result_shape(const py::array& points, FieldType t) {
  std::vector<py::ssize_t> shape(points.shape(), points.shape() + points.ndim() - 1);
  for (py::ssize_t d : value_shape(t)) shape.push_back(d);
  return shape;
}

// A single point gives a float for a scalar field (not a 0-d array).
py::object finish(py::array out, const py::array& points, FieldType t) {
  if (points.ndim() == 1 && t == FieldType::Scalar) return py::float_(double(*static_cast<const float*>(out.data())));
  return out;
}

py::object evaluate_at(const PyField& f, py::handle obj) {
  const Points pts = points_array(obj, "evaluating a field");
  const Tape& tape = f.program();
  py::array_t<float> out(result_shape(pts, f.field.type()));
  const size_t n = size_t(pts.size() / 3);
  {
    const Unlocked unlocked;
    evaluate_points(tape, pts.data(), n, out.mutable_data());
  }
  return finish(std::move(out), pts, f.field.type());
}

// Guaranteed bounds over boxes [lo, hi] (corners of shape (3,) or (N, 3)).
py::tuple bounds_over(const PyField& f, py::handle lo_obj, py::handle hi_obj) {
  const Points lo = points_array(lo_obj, "bounds (lo)"), hi = points_array(hi_obj, "bounds (hi)");
  if (lo.ndim() != hi.ndim() || !std::equal(lo.shape(), lo.shape() + lo.ndim(), hi.shape()))
    throw py::value_error("bounds: lo and hi must have the same shape");
  const Tape& tape = f.program();
  const FieldType t = f.field.type();
  py::array_t<float> lower(result_shape(lo, t)), upper(result_shape(lo, t));
  const size_t n = size_t(lo.size() / 3), nc = tape.output_count();
  const float *l = lo.data(), *h = hi.data();
  float *ol = lower.mutable_data(), *oh = upper.mutable_data();
  for (size_t i = 0; i < 3 * n; ++i)
    if (!(l[i] <= h[i])) throw py::value_error("bounds: every lo must be at most its hi (and not NaN)");
  {
    const Unlocked unlocked;
    PerThread<std::unique_ptr<BoxEvaluator>> evaluators([&] { return make_box_evaluator(tape); });
    for_each_batch(int64_t(n), 64, evaluators, [&](std::unique_ptr<BoxEvaluator>& ev, int64_t begin, int64_t end) {
      Bound b[9];
      for (int64_t i = begin; i < end; ++i) {
        const float* p = l + 3 * i;
        const float* q = h + 3 * i;
        ev->eval({p[0], q[0]}, {p[1], q[1]}, {p[2], q[2]}, b);
        for (size_t k = 0; k < nc; ++k) {  // a bound that may hold NaN guarantees nothing
          ol[size_t(i) * nc + k] = b[k].nan ? NAN : b[k].v.lo;
          oh[size_t(i) * nc + k] = b[k].nan ? NAN : b[k].v.hi;
        }
      }
    });
  }
  return py::make_tuple(finish(std::move(lower), lo, t), finish(std::move(upper), lo, t));
}

// Operators: felt::Error from the algebra (a type mismatch) is a TypeError in Python.
template <class Op>
py::object binary(py::handle a, py::handle b, Op&& op) {
  const auto x = field_operand(a), y = field_operand(b);
  if (!x || !y) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
  try {
    return py::cast(PyField{op(*x, *y), nullptr});
  } catch (const Error& e) { throw py::type_error(e.what()); }
}

const char* kind_name(FieldType t) {
  return t == FieldType::Scalar ? "scalar" : t == FieldType::Vector ? "vector" : "matrix";
}

}  // namespace

void bind_fields(py::module_& m) {
  py::class_<PyField> c(m, "Field", R"doc(A scalar, vector or matrix field: a function of 3D position.

Build fields with felt.identity(), constants, the builtins (felt.perlin, felt.grad, ...)
and Python operators, which follow FELT: ``a * b`` scales by a scalar, is the inner
product of two vectors and the matrix product of matrices and vectors (``@`` is the same
for matrices and vectors). Building costs nothing; call the field on points to evaluate:
``f(points)`` for points of shape (N, 3) returns (N,), (N, 3) or (N, 3, 3).)doc");
  c.def_property_readonly(
      "type", [](const PyField& f) { return kind_name(f.field.type()); }, "'scalar', 'vector' or 'matrix'");
  c.def("__call__", &evaluate_at, py::arg("points"),
        "Values at points of shape (N, 3) (or (..., 3)): shape (N,), (N, 3) or (N, 3, 3); a float for one scalar "
        "point. Evaluated on all cores without the GIL; the same bits on any thread count.");
  c.def("bounds", &bounds_over, py::arg("lo"), py::arg("hi"),
        "Guaranteed (lower, upper) bounds of the field over the box [lo, hi] (corners of shape (3,), or (N, 3) for N "
        "boxes), from the interval evaluator; NaN where the field may be NaN there.");
  c.def(
      "gradient",
      [](const PyField& f, py::handle points) {
        Field g;
        try {
          g = grad(f.field);
        } catch (const Error& e) { throw py::type_error(e.what()); }
        return evaluate_at(PyField{g, nullptr}, points);
      },
      py::arg("points"), "The exact gradient at points: grad(f)(points)");
  c.def("__add__",
        [](py::handle a, py::handle b) { return binary(a, b, [](const Field& x, const Field& y) { return x + y; }); });
  c.def("__radd__",
        [](py::handle a, py::handle b) { return binary(b, a, [](const Field& x, const Field& y) { return x + y; }); });
  c.def("__sub__",
        [](py::handle a, py::handle b) { return binary(a, b, [](const Field& x, const Field& y) { return x - y; }); });
  c.def("__rsub__",
        [](py::handle a, py::handle b) { return binary(b, a, [](const Field& x, const Field& y) { return x - y; }); });
  c.def("__mul__",
        [](py::handle a, py::handle b) { return binary(a, b, [](const Field& x, const Field& y) { return x * y; }); });
  c.def("__rmul__",
        [](py::handle a, py::handle b) { return binary(b, a, [](const Field& x, const Field& y) { return x * y; }); });
  c.def("__truediv__",
        [](py::handle a, py::handle b) { return binary(a, b, [](const Field& x, const Field& y) { return x / y; }); });
  c.def("__rtruediv__",
        [](py::handle a, py::handle b) { return binary(b, a, [](const Field& x, const Field& y) { return x / y; }); });
  c.def("__pow__", [](py::handle a, py::handle b) {
    return binary(a, b, [](const Field& x, const Field& y) { return pow(x, y); });
  });
  c.def("__rpow__", [](py::handle a, py::handle b) {
    return binary(b, a, [](const Field& x, const Field& y) { return pow(x, y); });
  });
  // @: the products of matrices and vectors (FELT's `*` on them); not for scalars.
  auto matmul = [](const Field& x, const Field& y) {
    if (x.type() == FieldType::Scalar || y.type() == FieldType::Scalar)
      throw Error("@ multiplies matrices and vectors; use * to scale by a scalar");
    return x * y;
  };
  c.def("__matmul__", [matmul](py::handle a, py::handle b) { return binary(a, b, matmul); });
  c.def("__rmatmul__", [matmul](py::handle a, py::handle b) { return binary(b, a, matmul); });
  c.def("__neg__", [](const PyField& f) { return PyField{-f.field, nullptr}; });
  c.def("__pos__", [](const PyField& f) { return f; });
  c.def(
      "__getitem__",
      [](const PyField& f, py::handle index) {
        if (f.field.type() == FieldType::Scalar) throw py::type_error("a scalar field has no components");
        try {
          if (py::isinstance<py::tuple>(index)) {
            const auto ij = index.cast<std::pair<int, int>>();
            return PyField{component(f.field, ij.first, ij.second), nullptr};
          }
          const int i = index.cast<int>();
          return PyField{f.field.type() == FieldType::Matrix ? row(f.field, i) : component(f.field, i), nullptr};
        } catch (const Error& e) { throw py::index_error(e.what()); }
      },
      "v[i] is a component, m[i] a row and m[i, j] (or m[i][j]) an entry");
  c.def("__bool__", [](const PyField&) -> bool {
    throw py::type_error("a field has no truth value: compare its values, f(points) > 0");
  });
  c.def("__repr__", [](const PyField& f) { return std::string("<felt.Field ") + kind_name(f.field.type()) + ">"; });
  // NumPy defers to the field's reflected operators: array + field is a field.
  c.attr("__array_ufunc__") = py::none();

  m.def(
      "identity",
      [] {
        return PyField{identity(), nullptr};
      },
      "the vectorfield whose value is the position x");
  // bench/python_eval_bench.py's baseline: the C++ API's call for the same work, timed in
  // C++ (points already in a std::vector<Vec3>, program already compiled).
  m.def(
      "_cpp_api_seconds",
      [](const PyField& f, py::handle obj, int repeats) {
        const Points pts = points_array(obj, "_cpp_api_seconds");
        std::vector<Vec3> points(size_t(pts.size() / 3));
        std::memcpy(static_cast<void*>(points.data()), pts.data(), points.size() * sizeof(Vec3));
        const Tape& tape = f.program();
        const Unlocked unlocked;
        std::vector<double> seconds;
        for (int r = 0; r < repeats; ++r) {
          const auto start = std::chrono::steady_clock::now();
          const std::vector<float> values = evaluate_points(tape, points);
          seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
          if (values.size() != points.size() * tape.output_count()) throw Error("evaluate_points: wrong result size");
        }
        return seconds;
      },
      py::arg("field"), py::arg("points"), py::arg("repeats"));
  // FELT's tuples of fields: (x, y, z) of scalars is a vectorfield, of vectors (rows) a
  // matrixfield. A Python tuple already means a vector, so these have names.
  using MakeTuple = Field (*)(const Field&, const Field&, const Field&);
  auto bind_tuple = [&m](const char* name, FieldType part, MakeTuple make, std::array<const char*, 3> args,
                         const char* doc) {
    m.def(
        name,
        [name, part, make](py::handle first, py::handle second, py::handle third) {
          std::array<Field, 3> f;
          const py::handle given[3] = {first, second, third};
          for (int i = 0; i < 3; ++i) {
            const auto operand = field_operand(given[i]);
            if (!operand || operand->type() != part)
              throw py::type_error(
                  std::string(name) + ": argument " + std::to_string(i + 1) + " must be a " +
                  (part == FieldType::Scalar ? "scalar field or a number" : "vector field or a 3-vector") + ", got " +
                  (operand ? std::string("a ") + kind_name(operand->type()) + " field"
                           : "a Python " + py::str(py::type::of(given[i]).attr("__name__")).cast<std::string>()));
            f[size_t(i)] = *operand;
          }
          return PyField{make(f[0], f[1], f[2]), nullptr};
        },
        py::arg(args[0]), py::arg(args[1]), py::arg(args[2]), doc);
  };
  bind_tuple("vectorfield", FieldType::Scalar, make_vector, {"x", "y", "z"},
             "the vectorfield (x, y, z) of three scalar fields (or numbers), as FELT writes (x, y, z)");
  bind_tuple("matrixfield", FieldType::Vector, make_matrix, {"row0", "row1", "row2"},
             "the matrixfield of three vector fields (or 3-vectors) as its rows, as FELT writes (r0, r1, r2)");
  m.def(
      "constant",
      [](py::handle v) {
        const auto f = field_operand(v);
        if (!f) throw py::type_error("constant: expected a number, a 3-vector or a 3x3 matrix");
        return PyField{*f, nullptr};
      },
      py::arg("value"), "a constant scalar, vector or matrix field");
}

}  // namespace felt::python
