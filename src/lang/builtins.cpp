// Every builtin of the language, registered once.
#include "lang/builtins.h"
#include "lang/builtin_kinds.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "field/evaluate.h"
#include "grid/vdb_io.h"
#include "math/hash_rng.h"
#include "noise/fft_noise.h"
#include "noise/noise_fields.h"
#include "render/image.h"
#include "util/error.h"
#include "util/output_path.h"

namespace felt::lang {

namespace {

using namespace kinds;

Param p(const std::string& name, Type t) { return {name, t, false, {}, {}}; }
Param opt(const std::string& name, Type t, Value def) { return {name, t, true, std::move(def), {}}; }

Kind plain_of(Kind k) {
  switch (k) {
    case Kind::ScalarField: return Kind::Float;
    case Kind::VectorField: return Kind::Vector;
    case Kind::MatrixField: return Kind::Matrix;
    default: return k;
  }
}

// A value read off a field that does not depend on position.
Value plain_value(const Field& f) {
  const FieldValue v = evaluate(f, Vec3(0, 0, 0));
  switch (f.type()) {
    case FieldType::Scalar: return v.scalar();
    case FieldType::Vector: return v.vector();
    case FieldType::Matrix: return v.matrix();
  }
  return {};
}

Field as_field(const Value& v) {
  if (auto* f = std::get_if<Field>(&v.v)) return *f;
  if (auto* d = std::get_if<float>(&v.v)) return Field(*d);
  if (auto* n = std::get_if<int64_t>(&v.v)) return Field(float(*n));
  if (auto* x = std::get_if<Vec3>(&v.v)) return Field(*x);
  if (auto* m = std::get_if<Mat3>(&v.v)) return Field(*m);
  throw Error("internal: value is not a field");
}

using FieldFn = std::function<Field(const std::vector<Field>&)>;

// Registers a field operation twice: on fields, and on plain values (the same op on
// constant fields, folded), so sqrt(2.0) is a float and sqrt(f) a scalarfield.
void lifted(Builtin& b, std::vector<Param> params, Kind result, FieldFn fn) {
  Overload on_fields;
  on_fields.params = params;
  on_fields.result = result;
  on_fields.impl = [fn, n = params.size()](const CallArgs& a) {
    std::vector<Field> fs;
    for (size_t i = 0; i < n; ++i) fs.push_back(as_field(a.values[i]));
    return Value(fn(fs));
  };
  Overload on_values;
  for (Param& q : params) q.type = Type(plain_of(q.type.kind));
  on_values.params = params;
  on_values.result = plain_of(result);
  on_values.impl = [fn, n = params.size()](const CallArgs& a) {
    std::vector<Field> fs;
    for (size_t i = 0; i < n; ++i) fs.push_back(as_field(a.values[i]));
    return plain_value(fn(fs));
  };
  b.overloads.push_back(std::move(on_values));
  b.overloads.push_back(std::move(on_fields));
}

}  // namespace

Interpolation interpolation_named(const std::string& s) {
  if (s == "linear") return Interpolation::Linear;
  if (s == "cubic") return Interpolation::Cubic;
  throw Error("interpolation must be \"linear\" or \"cubic\", got \"" + s + "\"");
}

Outside outside_named(const std::string& s) {
  if (s == "background") return Outside::Background;
  if (s == "extrapolate") return Outside::Extrapolate;
  if (s == "periodic") return Outside::Periodic;
  throw Error("outside must be \"background\", \"extrapolate\" or \"periodic\", got \"" + s + "\"");
}

Storage storage_named(const std::string& s) {
  if (s == "auto") return Storage::Auto;
  if (s == "dense") return Storage::Dense;
  if (s == "sparse") return Storage::Sparse;
  throw Error("storage must be \"auto\", \"dense\" or \"sparse\", got \"" + s + "\"");
}

namespace {

uint32_t seed_of(int64_t s) {
  if (s < 0 || s > int64_t(0xffffffffu)) throw Error("noise seed must be between 0 and 4294967295");
  return uint32_t(s);
}

// Cylindrical coordinates about an axis through `origin`: the height along the axis
// and the distance from it, as fields.
struct Axial {
  Field height, radius;
};
Axial axial(const Vec3& origin, const Vec3& axis_vector, const char* what) {
  const float n = length(axis_vector);
  if (!(n > 0)) throw Error(std::string(what) + " axis must not be zero");
  const Field axis(axis_vector / n);
  const Field d = identity() - Field(origin);
  const Field h = d * axis;
  return {h, length(d - h * axis)};
}

// The `path` argument with `frame` (if given) filled into its %04d.
std::string framed_path(const CallArgs& a, const char* what) {
  if (!a.given("frame")) return a.string("path");
  const int64_t frame = a.integer("frame");
  if (frame < 0 || frame > 999999999) throw Error(std::string(what) + ": frame must be between 0 and 999999999");
  return frame_path(a.string("path"), int(frame));
}

Registry make_registry() {
  Registry r;
  auto unary_scalar = [&](const char* name, const char* doc, Field (*fn)(const Field&)) {
    lifted(r.add(name, doc), {p("x", SF)}, SF, [fn](const std::vector<Field>& f) { return fn(f[0]); });
  };
  unary_scalar("abs", "absolute value", abs);
  unary_scalar("sqrt", "square root (NaN below zero)", sqrt);
  unary_scalar("exp", "e to the power x", exp);
  unary_scalar("log", "natural logarithm", log);
  unary_scalar("sin", "sine (radians)", sin);
  unary_scalar("cos", "cosine (radians)", cos);
  unary_scalar("acos", "arc cosine in radians, [0, pi] (NaN outside [-1, 1])", acos);
  unary_scalar("asin", "arc sine in radians, [-pi/2, pi/2] (NaN outside [-1, 1])", asin);
  unary_scalar("tan", "tangent (radians)", tan);
  unary_scalar("floor", "the largest integer not above x", floor);
  lifted(r.add("fract", "x - floor(x), in [0, 1] (1 only by rounding, for tiny negative x)"), {p("x", SF)}, SF,
         [](const std::vector<Field>& f) { return f[0] - floor(f[0]); });
  lifted(r.add("atan2", "atan2(y, x): the angle of the point (x, y) in radians, [-pi, pi]"), {p("y", SF), p("x", SF)},
         SF, [](const std::vector<Field>& f) { return atan2(f[0], f[1]); });
  lifted(r.add("mod", "a - b floor(a / b): in [0, b) for b > 0 (unlike %, which truncates like C)"),
         {p("a", SF), p("b", SF)}, SF, [](const std::vector<Field>& f) { return mod(f[0], f[1]); });
  unary_scalar("sign", "-1, 0 or 1", sign);
  unary_scalar("mask", "1 where x >= 0, else 0 (eq. 5.3)", mask);
  lifted(r.add("pow", "x to the power y (also written x ^ y)"), {p("x", SF), p("y", SF)}, SF,
         [](const std::vector<Field>& f) { return pow(f[0], f[1]); });
  lifted(r.add("min", "the smaller of a and b"), {p("a", SF), p("b", SF)}, SF,
         [](const std::vector<Field>& f) { return min(f[0], f[1]); });
  lifted(r.add("max", "the larger of a and b"), {p("a", SF), p("b", SF)}, SF,
         [](const std::vector<Field>& f) { return max(f[0], f[1]); });
  lifted(r.add("clamp", "x limited to [lo, hi]"), {p("x", SF), p("lo", SF), p("hi", SF)}, SF,
         [](const std::vector<Field>& f) { return clamp(f[0], f[1], f[2]); });
  {
    Builtin& b = r.add("select", "a where c >= 0, else b, point by point");
    for (Kind k : {SF, VF, MF})
      lifted(b, {p("c", SF), p("a", k), p("b", k)}, k,
             [](const std::vector<Field>& f) { return select(f[0], f[1], f[2]); });
  }
  lifted(r.add("dot", "inner product (same as a * b)"), {p("a", VF), p("b", VF)}, SF,
         [](const std::vector<Field>& f) { return dot(f[0], f[1]); });
  lifted(r.add("cross", "cross product"), {p("a", VF), p("b", VF)}, VF,
         [](const std::vector<Field>& f) { return cross(f[0], f[1]); });
  lifted(r.add("outer", "outer product: outer(a, b)[i][j] = a_i b_j"), {p("a", VF), p("b", VF)}, MF,
         [](const std::vector<Field>& f) { return outer(f[0], f[1]); });
  lifted(r.add("length", "Euclidean length"), {p("v", VF)}, SF,
         [](const std::vector<Field>& f) { return length(f[0]); });
  lifted(r.add("normalize", "v / length(v)"), {p("v", VF)}, VF,
         [](const std::vector<Field>& f) { return normalize(f[0]); });
  lifted(r.add("transpose", "matrix transpose"), {p("m", MF)}, MF,
         [](const std::vector<Field>& f) { return transpose(f[0]); });
  lifted(r.add("det", "determinant"), {p("m", MF)}, SF, [](const std::vector<Field>& f) { return det(f[0]); });
  lifted(r.add("inverse", "matrix inverse"), {p("m", MF)}, MF,
         [](const std::vector<Field>& f) { return inverse(f[0]); });
  lifted(r.add("trace", "sum of the diagonal"), {p("m", MF)}, SF,
         [](const std::vector<Field>& f) { return trace(f[0]); });
  {
    Builtin& b = r.add("component", "component i of a vector, or entry (i, j) of a matrix (also v[i], m[i][j])");
    add_overload(b, {p("v", V), p("i", I)}, F, [](const CallArgs& a) {
      const int64_t i = a.integer("i");
      if (i < 0 || i > 2) throw Error("component index " + std::to_string(i) + " is not 0, 1 or 2");
      return Value(a.vector("v")[int(i)]);
    });
    add_overload(b, {p("v", VF), p("i", I)}, SF, [](const CallArgs& a) {
      const int64_t i = a.integer("i");
      if (i < 0 || i > 2) throw Error("component index " + std::to_string(i) + " is not 0, 1 or 2");
      return Value(component(a.field("v"), int(i)));
    });
    add_overload(b, {p("m", MF), p("i", I), p("j", I)}, SF, [](const CallArgs& a) {
      if (a.integer("i") < 0 || a.integer("i") > 2 || a.integer("j") < 0 || a.integer("j") > 2)
        throw Error("matrix indices must be 0, 1 or 2");
      return Value(component(a.field("m"), int(a.integer("i")), int(a.integer("j"))));
    });
  }

  // Fields
  add_overload(r.add("identity", "the vectorfield whose value is the position x"), {}, VF,
               [](const CallArgs&) { return Value(identity()); });
  add_overload(r.add("scalarfield", "a constant scalarfield (numbers also promote by themselves)"), {p("value", SF)},
               SF, [](const CallArgs& a) { return a.get("value"); });
  add_overload(r.add("vectorfield", "a constant vectorfield"), {p("value", VF)}, VF,
               [](const CallArgs& a) { return a.get("value"); });
  add_overload(r.add("colorfield", "a constant colorfield (a vectorfield holding RGB)"), {p("value", VF)}, VF,
               [](const CallArgs& a) { return a.get("value"); });
  add_overload(r.add("matrixfield", "a constant matrixfield"), {p("value", MF)}, MF,
               [](const CallArgs& a) { return a.get("value"); });
  {
    Builtin& b = r.add("float", "convert to float");
    add_overload(b, {p("x", F)}, F, [](const CallArgs& a) { return Value(a.number("x")); });
  }
  {
    Builtin& b = r.add("int", "convert to int, truncating toward zero");
    add_overload(b, {p("x", F)}, I, [](const CallArgs& a) {
      const double x = a.number("x");
      if (!(std::fabs(x) < 9.2e18)) throw Error("int() of a value out of range");
      return Value(int64_t(x));
    });
  }
  {
    Builtin& b = r.add("vector", "a vector from three numbers (same as (x, y, z))");
    add_overload(b, {p("x", F), p("y", F), p("z", F)}, V,
                 [](const CallArgs& a) { return Value(Vec3(a.number("x"), a.number("y"), a.number("z"))); });
  }
  {
    Builtin& b = r.add("grad", "exact gradient: grad(s)[i] = ds/dx_i, grad(v)[i][j] = dv_j/dx_i");
    add_overload(b, {p("f", SF)}, VF, [](const CallArgs& a) { return Value(grad(a.field("f"))); });
    add_overload(b, {p("f", VF)}, MF, [](const CallArgs& a) { return Value(grad(a.field("f"))); });
  }
  add_overload(r.add("div", "divergence of a vectorfield"), {p("v", VF)}, SF,
               [](const CallArgs& a) { return Value(div(a.field("v"))); });
  add_overload(r.add("curl", "curl of a vectorfield"), {p("v", VF)}, VF,
               [](const CallArgs& a) { return Value(curl(a.field("v"))); });
  {
    Builtin& b = r.add("compose", "compose(A, X): A evaluated at the positions X(x)");
    for (Kind k : {SF, VF, MF})
      add_overload(b, {p("a", k), p("x", VF)}, k,
                   [](const CallArgs& a) { return Value(compose(a.field("a"), a.field("x"))); });
  }
  {
    Builtin& b = r.add("advect", "advect(A, u, dt) = compose(A, identity() - dt * u), eq. 6.4");
    for (Kind k : {SF, VF, MF})
      add_overload(b, {p("a", k), p("u", VF), p("dt", SF)}, k,
                   [](const CallArgs& a) { return Value(advect(a.field("a"), a.field("u"), a.field("dt"))); });
  }
  {
    Builtin& b = r.add("evaluate", "the value of a field at a point");
    add_overload(b, {p("f", SF), p("point", V)}, F,
                 [](const CallArgs& a) { return Value(evaluate(a.field("f"), a.vector("point")).scalar()); });
    add_overload(b, {p("f", VF), p("point", V)}, V,
                 [](const CallArgs& a) { return Value(evaluate(a.field("f"), a.vector("point")).vector()); });
    add_overload(b, {p("f", MF), p("point", V)}, M,
                 [](const CallArgs& a) { return Value(evaluate(a.field("f"), a.vector("point")).matrix()); });
  }

  // Domains and caches
  {
    Builtin& b = r.add("domain", "an oriented box: domain d(origin, lengths, orientation, dx, dy, dz)");
    add_overload(b, {p("origin", V), p("lengths", V), p("orientation", V), p("dx", F), p("dy", F), p("dz", F)}, D,
                 [](const CallArgs& a) {
                   return Value(Domain(a.vector("origin"), a.vector("lengths"), a.vector("orientation"),
                                       Vec3(a.number("dx"), a.number("dy"), a.number("dz"))));
                 });
    add_overload(b, {p("origin", V), p("lengths", V), p("orientation", V), p("cellsize", F)}, D, [](const CallArgs& a) {
      const float h = a.number("cellsize");
      return Value(Domain(a.vector("origin"), a.vector("lengths"), a.vector("orientation"), Vec3(h, h, h)));
    });
  }
  {
    const char* outside_details =
        "outside = \"background\": beyond the outermost cell centres the value is held to the domain's faces,\n"
        "    then it is `background` (a vectorcache's is a vector: (1, 0, 0) for a field of unit x vectors)\n"
        "outside = \"extrapolate\": continued linearly to all of space, with the interpolant's value and slope at\n"
        "    the nearest point of the cell centres' hull (an affine field reads back exactly: SELMA's maps)\n"
        "outside = \"periodic\": the cache repeats across space, its period the domain\n"
        "storage = \"auto\": cachewrite evaluates only the bricks of 8^3 cells where the field's interval bounds\n"
        "    leave its value open; the cache is sparse (only those bricks stored) when they are at most a quarter\n"
        "    of all, at most half of a cache over 1 GiB dense, or when a dense grid would not fit in memory, and\n"
        "    dense otherwise (its random reads are faster)\n"
        "storage = \"dense\" or \"sparse\": that storage, whatever the bricks";
    const char* clamp_details =
        "\nlowest = L, highest = H: the values are clamped to [L, H], a level set's narrow band: a brick whose\n"
        "    bounds lie wholly below L (or above H) holds L (H) unevaluated, so a band makes a level set sparse";
    auto cache_of = [](FieldType t) {
      return [t](const CallArgs& a) {
        const Vec3 background = t == FieldType::Vector ? a.vector("background") : Vec3(float(a.number("background")));
        GridOptions options;
        options.storage = storage_named(a.string("storage"));
        if (t == FieldType::Scalar) {
          options.clamp = {float(a.number("lowest")), float(a.number("highest"))};
          if (!(options.clamp.lowest <= options.clamp.highest))
            throw Error("scalarcache: lowest must not exceed highest");
        }
        return Value(
            std::make_shared<Cache>(a.domain("domain"), t, background, outside_named(a.string("outside")), options));
      };
    };
    Builtin& s = r.add("scalarcache",
                       "a grid of scalars over a domain: scalarcache c(d, background = 0, outside = \"background\", "
                       "storage = \"auto\", lowest = -inf, highest = inf)");
    s.details = std::string(outside_details) + clamp_details;
    add_overload(s,
                 {p("domain", D), opt("background", F, 0.0), opt("outside", S, std::string("background")),
                  opt("storage", S, std::string("auto")), opt("lowest", F, -double(INFINITY)),
                  opt("highest", F, double(INFINITY))},
                 SC, cache_of(FieldType::Scalar));
    Builtin& v =
        r.add("vectorcache", "a grid of vectors over a domain: vectorcache c(d, background = (0, 0, 0), outside = "
                             "\"background\", storage = \"auto\")");
    v.details = outside_details;
    add_overload(v,
                 {p("domain", D), opt("background", V, Vec3(0, 0, 0)), opt("outside", S, std::string("background")),
                  opt("storage", S, std::string("auto"))},
                 VC, cache_of(FieldType::Vector));
  }
  {
    Builtin& b = r.add("cachewrite", "sample a field at every cell centre of the cache, on all cores");
    b.details =
        "Only the bricks of 8^3 cells where the field's interval bounds leave its value open are evaluated (the rest\n"
        "hold the bound's value, or the cache's clamp); the cache then stores them sparsely or densely as its storage\n"
        "says (help scalarcache). A write of more than two seconds reports its bricks, storage and time.";
    auto write = [](const CallArgs& a) {
      const auto start = std::chrono::steady_clock::now();
      const std::shared_ptr<Cache>& c = a.cache("cache");
      c->write(a.field("f"));
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (seconds > 2.0) {
        char line[160];
        std::snprintf(line, sizeof line, " in %.2f s\n", seconds);
        (a.err ? *a.err : std::cerr) << "cachewrite: " << c->domain().describe() << ", "
                                     << c->grid()->describe_storage() << line << std::flush;
      }
      return Value();
    };
    add_overload(b, {p("cache", SC), p("f", SF)}, VOID, write);
    add_overload(b, {p("cache", VC), p("f", VF)}, VOID, write);
  }
  {
    Builtin& b = r.add("cacheread", "the field interpolating a cache (interpolation = \"linear\" or \"cubic\")");
    add_overload(b, {p("cache", SC), opt("interpolation", S, std::string("linear"))}, SF, [](const CallArgs& a) {
      return Value(a.cache("cache")->read(interpolation_named(a.string("interpolation"))));
    });
    add_overload(b, {p("cache", VC), opt("interpolation", S, std::string("linear"))}, VF, [](const CallArgs& a) {
      return Value(a.cache("cache")->read(interpolation_named(a.string("interpolation"))));
    });
  }
  {
    Builtin& b = r.add(
        "writecache", "save a cache as an OpenVDB grid: writecache(c, \"f.%04d.vdb\", name = \"density\", frame = 12)");
    b.details =
        "writecache(cache, path, name = \"density\" | \"vel\", frame = F (fills %04d in path), append = false)\n"
        "Scalar caches are FloatGrids (of class fog volume when their background is 0), vector caches Vec3SGrids of\n"
        "contravariant-relative vectors (Houdini's and Blender's conventions for density and vel).\n"
        "append = true adds the grid to the file this run last wrote at that path (a frame's grids in one\n"
        "file: density, then vel); without it, or for a file of an earlier run, the file is replaced.";
    for (Kind k : {SC, VC})
      add_overload(b,
                   {p("cache", k), p("path", S), opt("name", S, std::string(k == SC ? "density" : "vel")),
                    unset_param("frame", I, "none"), opt("append", B, false)},
                   VOID, [](const CallArgs& a) {
                     const std::string path = a.output_path(framed_path(a, "writecache"));
                     RunLog* log = a.render ? a.render->log.get() : nullptr;
                     std::vector<std::pair<std::string, GridRef>> grids;
                     if (log) {
                       auto& recent = log->vdb_files;
                       auto it =
                           std::find_if(recent.begin(), recent.end(), [&](const auto& f) { return f.first == path; });
                       if (it != recent.end()) {
                         if (a.get("append").as_bool()) grids = std::move(it->second);
                         recent.erase(it);
                       }
                     }
                     std::erase_if(grids, [&](const auto& g) { return g.first == a.string("name"); });
                     grids.emplace_back(a.string("name"), a.cache("cache")->grid());
                     write_vdb(path, grids);
                     if (log) {
                       log->vdb_files.emplace_back(path, std::move(grids));
                       if (log->vdb_files.size() > RunLog::kRecentVdbFiles)
                         log->vdb_files.erase(log->vdb_files.begin());
                     }
                     return Value();
                   });
  }
  {
    auto reader = [](FieldType t) {
      return [t](const CallArgs& a) {
        const std::string path = framed_path(a, "readcache");
        GridRef g = read_vdb(path, a.string("name"));
        if (g->components() != component_count(t))
          throw Error("'" + path + "': grid '" + a.string("name") + "' is not a " +
                      (t == FieldType::Scalar ? "scalar" : "vector") + " grid");
        auto c = std::make_shared<Cache>(g->domain(), t, g->background_vector());
        c->assign(g);
        return Value(c);
      };
    };
    add_overload(
        r.add("readcache", "load a scalar grid from a .vdb file: readcache(\"f.%04d.vdb\", \"gridname\", frame = 12)"),
        {p("path", S), opt("name", S, std::string("")), unset_param("frame", I, "none")}, SC,
        reader(FieldType::Scalar));
    add_overload(r.add("readvectorcache", "load a vector grid from a .vdb file (frame = F fills %04d)"),
                 {p("path", S), opt("name", S, std::string("")), unset_param("frame", I, "none")}, VC,
                 reader(FieldType::Vector));
  }

  // Noise
  add_overload(
      r.add("random",
            "a uniform number in [0, 1), a pure function of (seed, index): the same on any thread count or run"),
      {p("seed", I), opt("index", I, int64_t(0))}, F, [](const CallArgs& a) {
        const uint64_t i = uint64_t(a.integer("index"));
        return Value(double(unit_float(hash32(seed_of(a.integer("seed")), uint32_t(i), uint32_t(i >> 32)))));
      });
  add_overload(r.add("perlin", "Perlin's improved noise (2002), range about [-1, 1]"), {opt("seed", I, int64_t(0))}, SF,
               [](const CallArgs& a) { return Value(perlin(seed_of(a.integer("seed")))); });
  add_overload(r.add("worley", "cellular noise: distance to the nearest feature point"), {opt("seed", I, int64_t(0))},
               SF, [](const CallArgs& a) { return Value(worley(seed_of(a.integer("seed")))); });
  add_overload(
      r.add("fractalsum", "eq. 3.6: sum of rough^i noise(x freq fjump^i), fractional octaves allowed"),
      {p("noise", SF), opt("octaves", F, 4.0), opt("freq", F, 1.0), opt("fjump", F, 2.0), opt("rough", F, 0.5)}, SF,
      [](const CallArgs& a) {
        return Value(
            fractal_sum(a.field("noise"), a.number("octaves"), a.number("freq"), a.number("fjump"), a.number("rough")));
      });
  add_overload(r.add("fftnoise", "Gaussian noise with a Gaussian spectrum (fig. 3.4): zero mean, unit variance, tiling "
                                 "space with the domain as its period"),
               {p("domain", D), opt("length", F, 0.25), opt("seed", I, int64_t(0))}, SF, [](const CallArgs& a) {
                 return Value(grid_field(fft_noise(a.domain("domain"), a.number("length"), seed_of(a.integer("seed"))),
                                         Interpolation::Cubic));
               });
  add_overload(
      r.add("noisyvelocity", "eq. 3.9: (N(x), N(x + dx1), N(x + dx2))"),
      {p("noise", SF), opt("dx1", V, Vec3(0.37f, 1.73f, 2.11f)), opt("dx2", V, Vec3(4.19f, 3.07f, 5.71f))}, VF,
      [](const CallArgs& a) { return Value(noisy_velocity(a.field("noise"), a.vector("dx1"), a.vector("dx2"))); });

  // Level sets, positive inside
  add_overload(r.add("sphere", "level set of a sphere: radius - |x - center|"), {p("center", V), p("radius", F)}, SF,
               [](const CallArgs& a) {
                 return Value(Field(a.number("radius")) - length(identity() - Field(a.vector("center"))));
               });
  add_overload(r.add("plane", "level set of a half space: positive on the side the normal points away from"),
               {p("point", V), p("normal", V)}, SF, [](const CallArgs& a) {
                 const float n = length(a.vector("normal"));
                 if (!(n > 0)) throw Error("plane normal must not be zero");
                 return Value((Field(a.vector("point")) - identity()) * Field(a.vector("normal") / n));
               });
  add_overload(r.add("box", "level set of an axis-aligned box (exact signed distance)"), {p("center", V), p("size", V)},
               SF, [](const CallArgs& a) {
                 const Field d = identity() - Field(a.vector("center"));
                 Field q[3];
                 for (int i = 0; i < 3; ++i) q[i] = abs(component(d, i)) - Field(0.5f * a.vector("size")[i]);
                 const Field zero(0.0f);
                 const Field outside = length(make_vector(max(q[0], zero), max(q[1], zero), max(q[2], zero)));
                 const Field inside = min(max(q[0], max(q[1], q[2])), zero);
                 return Value(-(outside + inside));
               });
  add_overload(r.add("torus", "level set of a torus: torus(center, axis, R, r)"),
               {p("center", V), p("axis", V), p("R", F), p("r", F)}, SF, [](const CallArgs& a) {
                 const Axial c = axial(a.vector("center"), a.vector("axis"), "torus");
                 const Field radial = c.radius - Field(a.number("R"));
                 return Value(Field(a.number("r")) - sqrt(radial * radial + c.height * c.height));
               });
  add_overload(r.add("cone", "level set of a capped cone: cone(apex, axis, half_angle, height)"),
               {p("apex", V), p("axis", V), p("half_angle", F), p("height", F)}, SF, [](const CallArgs& a) {
                 const Axial ax = axial(a.vector("apex"), a.vector("axis"), "cone");
                 const Field h = ax.height, q = ax.radius;
                 const float c = float(std::cos(a.number("half_angle"))), s = float(std::sin(a.number("half_angle")));
                 const Field side = h * Field(s) - q * Field(c);
                 return Value(min(side, min(h, Field(a.number("height")) - h)));
               });

  register_render_builtins(r);
  register_shape_builtins(r);
  register_fluid_builtins(r);
  register_particle_builtins(r);

  // Arrays, strings, output
  {
    Builtin& b = r.add("size", "number of elements of an array");
    Overload o;
    o.params = {p("array", Type(Kind::Error, true))};  // any array: checked specially
    o.result = I;
    o.impl = [](const CallArgs& a) { return Value(int64_t(a.get("array").as_array()->size())); };
    b.overloads.push_back(std::move(o));
  }
  {
    Builtin& b = r.add("print", "print values on one line: floats as the shortest decimal that reads back as the same "
                                "float, vectors as (x, y, z)");
    Overload o;
    o.variadic = true;
    o.result = VOID;
    o.impl = [](const CallArgs&) { return Value(); };  // formatted by the interpreter, which knows the types
    b.overloads.push_back(std::move(o));
  }
  add_overload(r.add("error", "stop the script with an error at this line: error(\"scheme must be ...\")"),
               {p("message", S)}, VOID, [](const CallArgs& a) -> Value { throw Error(a.string("message")); });
  return r;
}

}  // namespace

Param param(const std::string& name, Type t) { return p(name, t); }
Param optional_param(const std::string& name, Type t, Value def) { return opt(name, t, std::move(def)); }
Param unset_param(const std::string& name, Type t, std::string doc) { return {name, t, true, {}, std::move(doc)}; }

namespace {
size_t param_index(const std::vector<Param>* params, std::string_view name) {
  FELT_ASSERT(params != nullptr);
  for (size_t i = 0; i < params->size(); ++i)
    if ((*params)[i].name == name) return i;
  internal_error(__FILE__, __LINE__, ("a builtin reads an argument it does not declare: " + std::string(name)).c_str());
}
}  // namespace

bool CallArgs::given(std::string_view name) const {
  return !std::holds_alternative<std::monostate>(values[param_index(params, name)].v);
}

const Value& CallArgs::get(std::string_view name) const {
  const Value& v = values[param_index(params, name)];
  if (std::holds_alternative<std::monostate>(v.v))
    internal_error(__FILE__, __LINE__,
                   ("an argument without a default was read unchecked: " + std::string(name)).c_str());
  return v;
}

void add_overload(Builtin& b, std::vector<Param> params, Type result, std::function<Value(const CallArgs&)> impl) {
  Overload o;
  o.params = std::move(params);
  o.result = result;
  o.impl = std::move(impl);
  b.overloads.push_back(std::move(o));
}

std::string CallArgs::output_path(const std::string& path) const {
  if (!render || render->suffix.empty()) {
    check_output_path(path);
    if (render && render->log) render->log->frame_files.push_back(path);
    return path;
  }
  const size_t dot = path.find_last_of('.'), slash = path.find_last_of('/');
  const size_t at = dot != std::string::npos && (slash == std::string::npos || dot > slash) ? dot : path.size();
  const std::string tagged = path.substr(0, at) + render->suffix + path.substr(at);
  check_output_path(tagged);
  if (render->log) render->log->frame_files.push_back(tagged);
  return tagged;
}

std::string Overload::signature(const std::string& name) const {
  if (variadic) return name + "(...)";
  std::string s = type_name(result) + " " + name + "(";
  for (size_t i = 0; i < params.size(); ++i) {
    if (i) s += ", ";
    s += (params[i].type.kind == Kind::Error ? std::string("T[]") : type_name(params[i].type)) + " " + params[i].name;
    if (params[i].has_default && std::holds_alternative<std::monostate>(params[i].default_value.v)) {
      s += " = " + params[i].unset_doc;
    } else if (params[i].has_default) {
      // A constant field default shows its value: emission = (0, 0, 0).
      const Value& d = params[i].default_value;
      const bool constant_field = std::holds_alternative<Field>(d.v) && !d.as_field().node()->depends_on_position();
      const std::string v = constant_field
                                ? format_value(plain_value(d.as_field()), Type(plain_of(params[i].type.kind)))
                                : format_value(d, params[i].type);
      s += " = " + (params[i].type.kind == Kind::String ? "\"" + v + "\"" : v);
    }
  }
  return s + ")";
}

int overload_cost(const Overload& o, const std::vector<Type>& positional,
                  const std::vector<std::pair<std::string, Type>>& named, std::vector<int>& order) {
  if (o.variadic) {
    order.clear();
    return 0;
  }
  if (positional.size() > o.params.size()) return -1;
  order.assign(o.params.size(), -1);
  for (size_t i = 0; i < positional.size(); ++i) order[i] = int(i);
  for (size_t k = 0; k < named.size(); ++k) {
    auto it = std::find_if(o.params.begin(), o.params.end(), [&](const Param& p) { return p.name == named[k].first; });
    if (it == o.params.end() || order[size_t(it - o.params.begin())] != -1) return -1;
    order[size_t(it - o.params.begin())] = int(positional.size() + k);
  }
  int cost = 0;
  for (size_t i = 0; i < o.params.size(); ++i) {
    if (order[i] < 0) {
      if (!o.params[i].has_default) return -1;
      continue;
    }
    const size_t a = size_t(order[i]);
    const Type& at = a < positional.size() ? positional[a] : named[a - positional.size()].second;
    int c;
    if (o.params[i].type.kind == Kind::Error && o.params[i].type.array) c = at.array ? 0 : -1;  // any array
    else if (at.kind == Kind::Error && at.array && !o.params[i].type.array) c = -1;  // an empty list is no scalar
    else c = conversion_cost(at, o.params[i].type);
    if (c < 0) return -1;
    cost += c;
  }
  return cost;
}

const Overload* resolve_overload(const Builtin& b, const std::vector<Type>& positional,
                                 const std::vector<std::pair<std::string, Type>>& named, std::vector<int>& order,
                                 std::string& why, const std::string& what) {
  const Overload* best = nullptr;
  int best_cost = 1 << 30;
  bool ambiguous = false;
  std::vector<int> best_order, ord;
  for (const Overload& o : b.overloads) {
    const int cost = overload_cost(o, positional, named, ord);
    if (o.variadic) {
      order.clear();
      return &o;
    }
    if (cost < 0) continue;
    if (cost < best_cost) {
      best = &o;
      best_cost = cost;
      best_order = ord;
      ambiguous = false;
    } else if (cost == best_cost) {
      ambiguous = true;
    }
  }
  if (!best) {
    std::string got;
    for (size_t i = 0; i < positional.size() + named.size(); ++i) {
      if (i) got += ", ";
      if (i >= positional.size()) got += named[i - positional.size()].first + " = ";
      got += type_name(i < positional.size() ? positional[i] : named[i - positional.size()].second);
    }
    std::string cands;
    for (const Overload& o : b.overloads) cands += "\n    " + o.signature(b.name);
    why = "no " + what + " takes (" + got + "); candidates are:" + cands;
    return nullptr;
  }
  if (ambiguous) {
    why = "ambiguous call to " + what;
    return nullptr;
  }
  order = best_order;
  return best;
}

std::vector<Value> bind_arguments(const Overload& o, const std::vector<int>& order, const std::vector<Value>& values,
                                  const std::vector<Type>& types) {
  std::vector<Value> bound;
  for (size_t i = 0; i < o.params.size(); ++i) {
    const int k = i < order.size() ? order[i] : -1;
    if (k < 0) bound.push_back(o.params[i].default_value);
    else bound.push_back(convert(values[size_t(k)], types[size_t(k)], o.params[i].type));
  }
  return bound;
}

std::string print_line(const std::vector<Value>& values, const std::vector<Type>& types) {
  std::string line;
  for (size_t i = 0; i < values.size(); ++i) line += (i ? " " : "") + format_value(values[i], types[i]);
  return line;
}

Builtin& Registry::add(const std::string& name, const std::string& doc) {
  Builtin& b = builtins_[name];
  b.name = name;
  b.doc = doc;
  return b;
}

const Builtin* Registry::find(const std::string& name) const {
  auto it = builtins_.find(name);
  return it == builtins_.end() ? nullptr : &it->second;
}

const Registry& builtins() {
  static const Registry r = make_registry();
  return r;
}

Value convert(const Value& v, const Type& from, const Type& to) {
  if (from == to || to.kind == Kind::Error || from.array) return v;
  switch (to.kind) {
    case Kind::Float: return v.as_float();
    case Kind::ScalarField:
    case Kind::VectorField:
    case Kind::MatrixField: return as_field(v);
    default: return v;
  }
}

int host_conversion_cost(const Type& from, const Type& to) {
  const int cost = conversion_cost(from, to);
  if (cost >= 0 || !from.array || !to.array || from.is_error() || to.is_error()) return cost;
  return conversion_cost(from.element(), to.element());
}

Value convert_host(const Value& v, const Type& from, const Type& to) {
  if (!from.array || !to.array || from.kind == to.kind || from.is_error() || to.is_error()) return convert(v, from, to);
  auto converted = std::make_shared<Array>(to.kind);
  converted->reserve(v.as_array()->size());
  for (const Value& e : *v.as_array()) converted->push_back(convert(e, from.element(), to.element()));
  return converted;
}

std::string format_value(const Value& v, const Type& t) {
  // The shortest decimal that reads back as the same float32: 0.1 + 0.2 prints 0.3
  // (it is the float nearest 0.3), sqrt(2.0) prints 1.4142135.
  auto num = [](float x) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, x == 0 ? 0.0f : x);  // no "-0"
    return std::string(buf, r.ptr);
  };
  auto vec = [&](const Vec3& x) { return "(" + num(x.x) + ", " + num(x.y) + ", " + num(x.z) + ")"; };
  if (t.array) {
    std::string s = "[";
    const auto& a = *v.as_array();
    for (size_t i = 0; i < a.size(); ++i) s += (i ? ", " : "") + format_value(a[i], t.element());
    return s + "]";
  }
  switch (t.kind) {
    case Kind::Int: return std::to_string(v.as_int());
    case Kind::Float: return num(v.as_float());
    case Kind::Bool: return v.as_bool() ? "true" : "false";
    case Kind::String: return v.as_string();
    case Kind::Vector: return vec(v.as_vector());
    case Kind::Matrix: {
      const Mat3& m = v.as_matrix();
      return "(" + vec(m.row(0)) + ", " + vec(m.row(1)) + ", " + vec(m.row(2)) + ")";
    }
    case Kind::ScalarField:
    case Kind::VectorField:
    case Kind::MatrixField: return "<" + type_name(t) + ">";
    case Kind::Domain: return "<domain " + v.as_domain().describe() + ">";
    case Kind::ScalarCache:
    case Kind::VectorCache:
      return "<" + type_name(t) + " " + v.as_cache()->domain().describe() + ", " +
             v.as_cache()->grid()->describe_storage() + ">";
    case Kind::Camera:
      return "<camera " + std::to_string(v.as_camera().width()) + "x" + std::to_string(v.as_camera().height()) + ">";
    case Kind::Light: return v.as_light().kind == Light::Kind::Point ? "<point light>" : "<directional light>";
    case Kind::Shape:
      return "<shape " + std::to_string(v.as_shape().vertices.size()) + " vertices, " +
             std::to_string(v.as_shape().triangles.size()) + " triangles>";
    case Kind::Particles: return "<" + v.as_particles().describe() + ">";
    case Kind::Void:
    case Kind::Error: return "";
  }
  return "";
}

}  // namespace felt::lang
