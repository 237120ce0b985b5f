// Python <-> FELT values: the one conversion every call of the module goes through.
#include "values.h"

#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>

#include "geom/mesh.h"
#include "grid/cache.h"
#include "particles/particle_set.h"
#include "util/memory_limit.h"

namespace felt::python {

using lang::Kind;
using lang::Type;
using lang::TypedValue;
using lang::Value;

const Tape& PyField::program() const {
  if (!tape) tape = std::make_shared<const Tape>(compile({field}));
  return *tape;
}

namespace {

Kind field_kind(FieldType t) {
  return t == FieldType::Scalar ? Kind::ScalarField : t == FieldType::Vector ? Kind::VectorField : Kind::MatrixField;
}

std::string type_of(py::handle obj) { return py::str(py::type::of(obj).attr("__name__")).cast<std::string>(); }

bool is_number(py::handle obj) {
  return !py::isinstance<py::bool_>(obj) && !py::isinstance<py::array>(obj) &&
         (PyFloat_Check(obj.ptr()) || PyIndex_Check(obj.ptr()) || py::hasattr(obj, "__float__"));
}

// A list, tuple or NumPy array: what may read as a vector, a matrix or an array (not a
// str, nor a felt.Field, whose components index like a sequence's).
bool is_sequence(py::handle obj) {
  return py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj) || py::isinstance<py::array>(obj);
}

std::optional<Vec3> as_vec3(py::handle obj) {
  if (!is_sequence(obj)) return std::nullopt;
  const py::sequence s = py::reinterpret_borrow<py::sequence>(obj);
  if (py::len(s) != 3) return std::nullopt;
  float c[3];
  for (size_t i = 0; i < 3; ++i) {
    const py::object e = s[i];
    if (!is_number(e)) return std::nullopt;
    c[i] = e.cast<float>();
  }
  return Vec3(c[0], c[1], c[2]);
}

std::optional<Mat3> as_mat3(py::handle obj) {
  if (!is_sequence(obj)) return std::nullopt;
  const py::sequence s = py::reinterpret_borrow<py::sequence>(obj);
  if (py::len(s) != 3) return std::nullopt;
  Mat3 m;
  for (size_t i = 0; i < 3; ++i) {
    const auto r = as_vec3(s[i]);
    if (!r) return std::nullopt;
    m.m[i][0] = r->x;
    m.m[i][1] = r->y;
    m.m[i][2] = r->z;
  }
  return m;
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// An array of elements of one type: the lowest type of the promotion ladders every
// element converts to (ints and floats give float[], a number among fields a
// scalarfield[]).
TypedValue make_array(std::vector<TypedValue> elems) {
  if (elems.empty()) return {std::make_shared<lang::Array>(), Type(Kind::Error, true)};  // fits any array parameter
  Type common = elems[0].type;
  for (const TypedValue& e : elems) {
    if (e.type.array) throw py::type_error("FELT has no arrays of arrays");
    if (lang::conversion_cost(e.type, common) >= 0) continue;
    if (lang::conversion_cost(common, e.type) >= 0) {
      common = e.type;
      continue;
    }
    throw py::type_error("the elements of an array must share one type; got a " + type_name(common) + " and a " +
                         type_name(e.type));
  }
  auto array = std::make_shared<lang::Array>(common.kind);
  array->reserve(elems.size());
  for (const TypedValue& e : elems) array->push_back(lang::convert(e.value, e.type, common));
  return {array, Type(common.kind, true)};
}

TypedValue array_value(const py::array& a) {
  const auto kind = a.dtype().kind();
  const bool integer = kind == 'i' || kind == 'u', real = kind == 'f';
  if (!integer && !real)
    throw py::type_error("FELT takes arrays of numbers; got an array of dtype " +
                         py::str(a.dtype()).cast<std::string>());
  if (a.ndim() == 1) {
    if (integer) {
      const auto v = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
      return {std::make_shared<lang::Array>(std::vector<int64_t>(v.data(), v.data() + v.shape(0))),
              Type(Kind::Int, true)};
    }
    const auto v = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
    return {std::make_shared<lang::Array>(std::vector<float>(v.data(), v.data() + v.shape(0))),
            Type(Kind::Float, true)};
  }
  if (a.ndim() == 2 && a.shape(1) == 3) {
    const auto v = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
    std::vector<Vec3> points(size_t(v.shape(0)));
    std::memcpy(static_cast<void*>(points.data()), v.data(), points.size() * sizeof(Vec3));
    return {std::make_shared<lang::Array>(std::move(points)), Type(Kind::Vector, true)};
  }
  throw py::value_error("expected an array of shape (3,) (a vector), (3, 3) (a matrix), (N,) (numbers) or (N, 3) "
                        "(vectors); got shape " +
                        shape_text(a));
}

// The kinds an element converts to implicitly, nearest first (int -> float ->
// scalarfield, vector -> vectorfield, matrix -> matrixfield).
std::vector<Kind> promotions(Kind k) {
  switch (k) {
    case Kind::Int: return {Kind::Float, Kind::ScalarField};
    case Kind::Float: return {Kind::ScalarField};
    case Kind::Vector: return {Kind::VectorField};
    case Kind::Matrix: return {Kind::MatrixField};
    default: return {};
  }
}

// An array read as itself and as arrays of each promotion of its elements, which are
// converted only if a call chooses that reading.
void add_array_readings(const TypedValue& array, std::vector<Converted::Reading>& readings) {
  readings.push_back({array, array.type});
  if (array.type.array && !array.type.is_error())
    for (Kind k : promotions(array.type.kind)) readings.push_back({array, Type(k, true)});
}

// Everything but lists, tuples and arrays: one reading each.
TypedValue to_scalar_value(py::handle obj) {
  if (py::isinstance<py::bool_>(obj)) return {obj.cast<bool>(), Kind::Bool};
  if (PyFloat_Check(obj.ptr())) return {obj.cast<float>(), Kind::Float};
  if (PyIndex_Check(obj.ptr()) && !py::isinstance<py::array>(obj)) {
    const py::int_ i = py::reinterpret_steal<py::object>(PyNumber_Index(obj.ptr()));
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
    if (overflow)
      throw py::value_error("the integer " + std::string(py::str(obj)) + " does not fit FELT's int (64 bits)");
    return {int64_t(v), Kind::Int};
  }
  if (py::isinstance<py::str>(obj)) return {obj.cast<std::string>(), Kind::String};
  if (py::isinstance<PyField>(obj)) {
    const Field& f = obj.cast<const PyField&>().field;
    return {f, field_kind(f.type())};
  }
  if (py::isinstance<Domain>(obj)) return {obj.cast<Domain>(), Kind::Domain};
  if (py::isinstance<Cache>(obj)) {
    auto c = obj.cast<std::shared_ptr<Cache>>();
    return {c, c->type() == FieldType::Scalar ? Kind::ScalarCache : Kind::VectorCache};
  }
  if (py::isinstance<Camera>(obj)) return {obj.cast<Camera>(), Kind::Camera};
  if (py::isinstance<Light>(obj)) return {obj.cast<Light>(), Kind::Light};
  if (py::isinstance<Mesh>(obj)) return {std::shared_ptr<const Mesh>(obj.cast<std::shared_ptr<Mesh>>()), Kind::Shape};
  if (py::isinstance<ParticleSet>(obj))
    return {ParticlesRef(obj.cast<std::shared_ptr<ParticleSet>>()), Kind::Particles};
  if (is_number(obj)) return {obj.cast<float>(), Kind::Float};  // NumPy float scalars
  throw py::type_error("FELT has no value for a Python " + type_of(obj));
}

// What reading a list's elements as `as` costs: their promotions, as in scripts, but for
// int to float (Python writes 1 for 1.0, so [1, 2, 3] reads as [1.0, 2.0, 3.0] does).
int promotion_cost(const Converted::Reading& r) {
  const int cost = lang::host_conversion_cost(r.value.type, r.as);
  return r.value.type.kind == Kind::Int && r.as.kind != Kind::Int ? cost - 1 : cost;
}

Converted one_reading(TypedValue v) {
  const Type t = v.type;
  return {{{std::move(v), t}}};
}

}  // namespace

Converted to_value(py::handle obj) {
  Converted c;
  if (py::isinstance<py::array>(obj) || py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    if (py::isinstance<py::array>(obj) && py::reinterpret_borrow<py::array>(obj).ndim() == 0)
      return to_value(obj.attr("item")());  // a 0-d array is its element
    if (const auto v = as_vec3(obj)) c.readings.push_back({{*v, Kind::Vector}, Kind::Vector});
    if (const auto m = as_mat3(obj)) c.readings.push_back({{*m, Kind::Matrix}, Kind::Matrix});
    if (py::isinstance<py::array>(obj)) {
      add_array_readings(array_value(py::reinterpret_borrow<py::array>(obj)), c.readings);
    } else {
      std::vector<TypedValue> elems;
      for (py::handle e : py::reinterpret_borrow<py::sequence>(obj)) elems.push_back(to_value(e).natural());
      add_array_readings(make_array(std::move(elems)), c.readings);
    }
    return c;
  }
  return one_reading(to_scalar_value(obj));
}

std::optional<std::vector<TypedValue>> choose_readings(const lang::Builtin& callee, const std::vector<Converted>& args,
                                                       const std::vector<std::string>& names) {
  const size_t n = args.size(), n_positional = n - names.size();
  // Every combination of readings, the first argument's changing fastest; at most 4
  // readings each, so six lists have 4096 (more are left unexplored past that). The
  // cheapest wins, promotions counted as in scripts: [0.1, 0.2, 0.3] and [1, 2, 3] are a
  // float[] where float[] and vectorfield both fit (exact against one promotion).
  constexpr size_t kMostCombinations = 4096;
  std::vector<size_t> pick(n, 0), best;
  int best_cost = -1;
  size_t best_rank = 0;
  const lang::Overload* best_overload = nullptr;
  std::vector<int> best_order;
  std::vector<Type> positional(n_positional);
  std::vector<std::pair<std::string, Type>> named(names.size());
  std::vector<int> order;
  for (size_t combination = 0; combination < kMostCombinations; ++combination) {
    size_t rank = 0;
    int promoted = 0;  // element promotions cost as the call's own do
    for (size_t i = 0; i < n; ++i) {
      const Converted::Reading& r = args[i].readings[pick[i]];
      if (i < n_positional) positional[i] = r.as;
      else named[i - n_positional] = {names[i - n_positional], r.as};
      rank += pick[i];
      promoted += promotion_cost(r);
    }
    for (const lang::Overload& o : callee.overloads) {
      const int call_cost = lang::overload_cost(o, positional, named, order);
      const int cost = call_cost < 0 ? -1 : call_cost + promoted;
      if (cost >= 0 && (best_cost < 0 || cost < best_cost || (cost == best_cost && rank < best_rank))) {
        best_cost = cost;
        best_rank = rank;
        best = pick;
        best_overload = &o;
        best_order = order;
      }
    }
    size_t i = 0;  // the next combination
    while (i < n && ++pick[i] == args[i].readings.size()) pick[i++] = 0;
    if (i == n) break;
  }
  if (best_cost < 0) return std::nullopt;
  std::vector<TypedValue> chosen;
  for (size_t i = 0; i < n; ++i) {
    const Converted::Reading& r = args[i].readings[best[i]];
    chosen.push_back({lang::convert_host(r.value.value, r.value.type, r.as), r.as});
  }
  // An empty list takes the type of the parameter it fills (a library function's
  // checker needs one; a builtin's binds it as it is).
  for (size_t p = 0; p < best_order.size(); ++p) {
    const int a = best_order[p];
    const Type& want = best_overload->params[p].type;
    if (a >= 0 && chosen[size_t(a)].type.is_error() && want.array && !want.is_error())
      chosen[size_t(a)] = {std::make_shared<lang::Array>(want.kind), want};
  }
  return chosen;
}

py::object from_value(const TypedValue& tv) {
  const Value& v = tv.value;
  const Type& t = tv.type;
  if (t.array) {
    const lang::Array& a = *v.as_array();
    const py::ssize_t n = py::ssize_t(a.size());
    switch (t.kind) {
      case Kind::Float: {
        py::array_t<float> out(n);
        for (py::ssize_t i = 0; i < n; ++i) out.mutable_at(i) = a[size_t(i)].as_float();
        return out;
      }
      case Kind::Int: {
        py::array_t<int64_t> out(n);
        for (py::ssize_t i = 0; i < n; ++i) out.mutable_at(i) = a[size_t(i)].as_int();
        return out;
      }
      case Kind::Vector: {
        py::array_t<float> out({n, py::ssize_t(3)});
        float* p = out.mutable_data();
        for (py::ssize_t i = 0; i < n; ++i) {
          const Vec3 x = a[size_t(i)].as_vector();
          p[3 * i] = x.x;
          p[3 * i + 1] = x.y;
          p[3 * i + 2] = x.z;
        }
        return out;
      }
      default: {
        py::list out;
        for (const Value& e : a) out.append(from_value({e, t.element()}));
        return out;
      }
    }
  }
  switch (t.kind) {
    case Kind::Void: return py::none();
    case Kind::Int: return py::int_(v.as_int());
    case Kind::Float: return py::float_(double(v.as_float()));
    case Kind::Bool: return py::bool_(v.as_bool());
    case Kind::String: return py::str(v.as_string());
    case Kind::Vector: {
      const Vec3& x = v.as_vector();
      return py::make_tuple(x.x, x.y, x.z);
    }
    case Kind::Matrix: {
      const Mat3& m = v.as_matrix();
      return py::make_tuple(py::make_tuple(m.m[0][0], m.m[0][1], m.m[0][2]),
                            py::make_tuple(m.m[1][0], m.m[1][1], m.m[1][2]),
                            py::make_tuple(m.m[2][0], m.m[2][1], m.m[2][2]));
    }
    case Kind::ScalarField:
    case Kind::VectorField:
    case Kind::MatrixField: return py::cast(PyField{v.as_field(), nullptr});
    case Kind::Domain: return py::cast(v.as_domain());
    case Kind::ScalarCache:
    case Kind::VectorCache: return py::cast(v.as_cache());
    case Kind::Camera: return py::cast(v.as_camera());
    case Kind::Light: return py::cast(v.as_light());
    case Kind::Shape: return py::cast(std::const_pointer_cast<Mesh>(std::get<std::shared_ptr<const Mesh>>(v.v)));
    case Kind::Particles: return py::cast(std::const_pointer_cast<ParticleSet>(std::get<ParticlesRef>(v.v)));
    case Kind::Error: break;
  }
  throw py::type_error("a FELT value of type " + type_name(t) + " has no Python form");
}

lang::TypedValue to_script_value(py::handle obj) {
  TypedValue v = to_value(obj).natural();
  if (v.type.is_error())
    throw py::type_error(
        "an empty list has no element type here; give a builtin or a param one, or a list with elements");
  return v;
}

std::optional<Field> field_operand(py::handle obj) {
  if (py::isinstance<PyField>(obj)) return obj.cast<const PyField&>().field;
  if (py::isinstance<py::bool_>(obj)) return std::nullopt;
  if (is_number(obj)) return Field(obj.cast<float>());
  if (py::isinstance<py::array>(obj) || py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    if (const auto v = as_vec3(obj)) return Field(*v);
    if (const auto m = as_mat3(obj)) return Field(*m);
  }
  return std::nullopt;
}

py::array_t<float, py::array::c_style | py::array::forcecast> points_array(py::handle obj, const char* what) {
  py::array a;
  try {
    a = py::array::ensure(obj);
  } catch (const py::error_already_set&) {}
  if (!a || a.ndim() < 1 || a.shape(a.ndim() - 1) != 3 ||
      !(a.dtype().kind() == 'f' || a.dtype().kind() == 'i' || a.dtype().kind() == 'u'))
    throw py::value_error(
        std::string(what) + ": expected points of shape (N, 3) (or (..., 3)) of numbers; got " +
        (a ? "shape " + shape_text(a) + " of dtype " + py::str(a.dtype()).cast<std::string>() : "a " + type_of(obj)));
  // A broadcast view stands for any number of points in a few bytes: the float32 copy
  // and the values (up to 9 per point) are counted in 64 bits against the memory limit
  // before either is made.
  double coordinates = 1;
  for (py::ssize_t d = 0; d < a.ndim(); ++d) coordinates *= double(a.shape(d));
  const double bytes = coordinates * sizeof(float) * 4;
  if (bytes > double(memory_limit_bytes())) {
    PyErr_SetString(PyExc_MemoryError,
                    (std::string(what) + ": " + std::to_string(uint64_t(coordinates / 3)) + " points need up to " +
                     format_bytes(bytes) + " for their copy and values, more than the memory limit of " +
                     format_bytes(double(memory_limit_bytes())) + " (FELT_MEMORY_LIMIT)")
                        .c_str());
    throw py::error_already_set();
  }
  auto points = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!points) {
    PyErr_SetString(PyExc_MemoryError, (std::string(what) + ": the points could not be copied as float32").c_str());
    throw py::error_already_set();
  }
  return points;
}

py::array grid_array(const GridRef& stored) {
  // A sparse grid's array is a dense copy (checked against the memory limit).
  const GridRef grid = densified(stored);
  const py::ssize_t f = sizeof(float), nc = grid->components();
  std::vector<py::ssize_t> shape = {py::ssize_t(grid->nx()), py::ssize_t(grid->ny()), py::ssize_t(grid->nz())};
  std::vector<py::ssize_t> strides = {nc * f, nc * f * shape[0], nc * f * shape[0] * shape[1]};
  if (nc > 1) {
    shape.push_back(nc);
    strides.push_back(f);
  }
  // The capsule holds the grid, so the array keeps its values alive.
  auto* holder = new GridRef(grid);
  py::capsule owner(holder, [](void* p) { delete static_cast<GridRef*>(p); });
  py::array a(py::dtype::of<float>(), shape, strides, grid->data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

std::shared_ptr<const void> keep_alive(py::object obj) {
  PyObject* p = obj.release().ptr();
  return std::shared_ptr<const void>(p, [](const void* q) {
    if (!Py_IsInitialized()) return;  // the interpreter is gone: nothing left to free
    py::gil_scoped_acquire gil;
    Py_DECREF(static_cast<PyObject*>(const_cast<void*>(q)));
  });
}

}  // namespace felt::python
