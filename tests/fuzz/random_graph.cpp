// Random field graphs and the differential checks on them.
#include "random_graph.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <functional>

#include "field/compiled.h"
#include "field/eval_batch.h"
#include "field/evaluator.h"
#include "field/prune.h"
#include "field/region_bounds.h"
#include "field/tape.h"
#include "grid/cache.h"
#include "math/domain.h"
#include "noise/noise_fields.h"

namespace felt::fuzz {

namespace {

using T = FieldType;

// splitmix64: a tiny seeded generator, so a seed names one expression forever.
struct Rng {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  int below(int n) { return int(next() % uint64_t(n)); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * float(double(next() >> 11) * 0x1.0p-53); }
};

// Constants that exercise the identities and the edges (0, 1, -1) as well as ordinary
// values; never -0 (c + 0 is +0, which would make the open form differ by design).
float random_constant(Rng& r) {
  static const float special[] = {0.0f, 1.0f, -1.0f, 0.5f, 2.0f, 3.0f, -2.5f, 3.14159265f, 1e-3f, 100.0f};
  if (r.below(3) == 0) return special[r.below(10)];
  return r.uniform(-4, 4);
}

// (op, operand types) by result type. Operand types: S V M.
struct OpShape {
  const char* op;
  const char* kids;
};
const std::vector<OpShape>& shapes(T t) {
  static const std::vector<OpShape> s = {
      {"add", "SS"},   {"sub", "SS"},   {"mul", "SS"},  {"div", "SS"},       {"neg", "S"},      {"abs", "S"},
      {"sqrt", "S"},   {"exp", "S"},    {"log", "S"},   {"sin", "S"},        {"cos", "S"},      {"sign", "S"},
      {"mask", "S"},   {"pow", "SS"},   {"min", "SS"},  {"max", "SS"},       {"clamp", "SSS"},  {"select", "SSS"},
      {"dot", "VV"},   {"length", "V"}, {"comp", "V"},  {"entry", "M"},      {"trace", "M"},    {"det", "M"},
      {"perlin", "V"}, {"worley", "V"}, {"cache", "V"}, {"cubiccache", "V"}, {"compose", "SV"}, {"div_v", "V"}};
  static const std::vector<OpShape> v = {{"add", "VV"},    {"sub", "VV"},      {"neg", "V"},      {"scale", "SV"},
                                         {"divide", "VS"}, {"vec", "SSS"},     {"cross", "VV"},   {"matvec", "MV"},
                                         {"vecmat", "VM"}, {"normalize", "V"}, {"row", "M"},      {"grad", "S"},
                                         {"curl", "V"},    {"compose", "VV"},  {"select", "SVV"}, {"vcache", "V"}};
  static const std::vector<OpShape> m = {{"add", "MM"},    {"sub", "MM"},    {"neg", "M"},    {"scale", "SM"},
                                         {"divide", "MS"}, {"mat", "VVV"},   {"outer", "VV"}, {"transpose", "M"},
                                         {"inverse", "M"}, {"matmul", "MM"}, {"grad", "V"},   {"select", "SMM"}};
  return t == T::Scalar ? s : t == T::Vector ? v : m;
}

T type_of(char c) { return c == 'S' ? T::Scalar : c == 'V' ? T::Vector : T::Matrix; }

GenRef leaf(Rng& r, T t) {
  auto g = std::make_shared<Gen>();
  g->type = t;
  const int pick = r.below(3);
  if (t == T::Scalar && pick == 0) {
    g->op = "x";
    g->index = r.below(3);
  } else if (t == T::Vector && pick == 0) {
    g->op = "identity";
  } else {
    g->op = "const";
    for (int i = 0; i < component_count(t); ++i) g->c[i] = random_constant(r);
  }
  return g;
}

GenRef generate(Rng& r, T t, int budget) {
  if (budget <= 1 || r.below(8) == 0) return leaf(r, t);
  const auto& options = shapes(t);
  const OpShape& s = options[size_t(r.below(int(options.size())))];
  auto g = std::make_shared<Gen>();
  g->op = s.op;
  g->type = t;
  const int n = int(std::strlen(s.kids));
  for (int i = 0; i < n; ++i) g->kids.push_back(generate(r, type_of(s.kids[i]), (budget - 1) / n));
  if (g->op == "comp" || g->op == "row") g->index = r.below(3);
  if (g->op == "entry") g->index = r.below(9);
  if (g->op == "perlin" || g->op == "worley") g->index = r.below(3);
  return g;
}

// The caches the expressions read, one domain (rotated, so transforms are exercised).
const Domain& cache_domain() {
  static const Domain d({-1.5f, -1.5f, -1.5f}, {3, 3, 3}, {0.1f, 0.2f, 0.3f}, {0.25f, 0.25f, 0.25f});
  return d;
}
Field x_(int i) { return component(identity(), i); }
const GridRef& scalar_cache() {
  static const GridRef g = sample_to_grid(sin(constant(3.0f) * x_(0)) * x_(1) + x_(2), cache_domain());
  return g;
}
const GridRef& vector_cache() {
  static const GridRef g = sample_to_grid(make_vector(x_(1), x_(2) * x_(0), sin(x_(0))), cache_domain());
  return g;
}
const GridRef& zero_cache() {
  static const GridRef g =
      sample_to_grid(constant(0.0f), Domain({-1e4f, -1e4f, -1e4f}, {2e4f, 2e4f, 2e4f}, {0, 0, 0}, {5e3f, 5e3f, 5e3f}));
  return g;
}
const char* kCachePrelude =
    "domain fuzz_domain((-1.5, -1.5, -1.5), (3, 3, 3), (0.1, 0.2, 0.3), 0.25);\n"
    "scalarcache fuzz_cache(fuzz_domain);\n"
    "cachewrite(fuzz_cache, sin(3 * identity()[0]) * identity()[1] + identity()[2]);\n"
    "vectorcache fuzz_vcache(fuzz_domain);\n"
    "cachewrite(fuzz_vcache, (identity()[1], identity()[2] * identity()[0], sin(identity()[0])));\n";

std::string number(float v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return v < 0 ? "(" + s + ")" : s;
}

}  // namespace

GenRef random_expression(uint64_t seed, FieldType type, int size) {
  Rng r{seed};
  return generate(r, type, size);
}

Field build(const Gen& g, bool open) {
  std::vector<Field> k;
  for (const GenRef& kid : g.kids) k.push_back(build(*kid, open));
  const std::string& op = g.op;
  if (op == "const") {
    if (!open) {
      if (g.type == T::Scalar) return constant(g.c[0]);
      if (g.type == T::Vector) return constant(Vec3(g.c[0], g.c[1], g.c[2]));
      return constant(Mat3::from_rows({g.c[0], g.c[1], g.c[2]}, {g.c[3], g.c[4], g.c[5]}, {g.c[6], g.c[7], g.c[8]}));
    }
    // A cache of zeros reads exactly 0 wherever it is composed or differentiated, yet
    // no builder or compiler can see that it is constant.
    const Field zero_at_x0 = grid_field(zero_cache());
    Field c[9];
    for (int i = 0; i < component_count(g.type); ++i) c[i] = constant(g.c[i]) + zero_at_x0;
    if (g.type == T::Scalar) return c[0];
    if (g.type == T::Vector) return make_vector(c[0], c[1], c[2]);
    return make_matrix(make_vector(c[0], c[1], c[2]), make_vector(c[3], c[4], c[5]), make_vector(c[6], c[7], c[8]));
  }
  if (op == "x") return x_(g.index);
  if (op == "identity") return identity();
  if (op == "add") return k[0] + k[1];
  if (op == "sub") return k[0] - k[1];
  if (op == "mul" || op == "scale" || op == "matvec" || op == "vecmat" || op == "matmul") return k[0] * k[1];
  if (op == "div" || op == "divide") return k[0] / k[1];
  if (op == "neg") return -k[0];
  if (op == "abs") return abs(k[0]);
  if (op == "sqrt") return sqrt(k[0]);
  if (op == "exp") return exp(k[0]);
  if (op == "log") return log(k[0]);
  if (op == "sin") return sin(k[0]);
  if (op == "cos") return cos(k[0]);
  if (op == "sign") return sign(k[0]);
  if (op == "mask") return mask(k[0]);
  if (op == "pow") return pow(k[0], k[1]);
  if (op == "min") return min(k[0], k[1]);
  if (op == "max") return max(k[0], k[1]);
  if (op == "clamp") return clamp(k[0], k[1], k[2]);
  if (op == "select") return select(k[0], k[1], k[2]);
  if (op == "dot") return dot(k[0], k[1]);
  if (op == "length") return length(k[0]);
  if (op == "comp") return component(k[0], g.index);
  if (op == "entry") return component(k[0], g.index / 3, g.index % 3);
  if (op == "trace") return trace(k[0]);
  if (op == "det") return det(k[0]);
  if (op == "perlin") return compose(perlin(uint32_t(g.index)), k[0]);
  if (op == "worley") return compose(worley(uint32_t(g.index)), k[0]);
  if (op == "cache") return compose(grid_field(scalar_cache()), k[0]);
  if (op == "cubiccache") return compose(grid_field(scalar_cache(), Interpolation::Cubic), k[0]);
  if (op == "vcache") return compose(grid_field(vector_cache()), k[0]);
  if (op == "compose") return compose(k[0], k[1]);
  if (op == "div_v") return div(k[0]);
  if (op == "vec") return make_vector(k[0], k[1], k[2]);
  if (op == "cross") return cross(k[0], k[1]);
  if (op == "normalize") return normalize(k[0]);
  if (op == "row") return row(k[0], g.index);
  if (op == "grad") return grad(k[0]);
  if (op == "curl") return curl(k[0]);
  if (op == "mat") return make_matrix(k[0], k[1], k[2]);
  if (op == "outer") return outer(k[0], k[1]);
  if (op == "transpose") return transpose(k[0]);
  if (op == "inverse") return inverse(k[0]);
  throw std::logic_error("random_graph: no builder for op " + op);
}

std::string felt_source(const Gen& g, std::string& prelude) {
  std::vector<std::string> k;
  for (const GenRef& kid : g.kids) k.push_back(felt_source(*kid, prelude));
  const std::string& op = g.op;
  auto call = [&](const std::string& f) {
    std::string s = f + "(";
    for (size_t i = 0; i < k.size(); ++i) s += (i ? ", " : "") + k[i];
    return s + ")";
  };
  auto infix = [&](const char* o) { return "(" + k[0] + " " + o + " " + k[1] + ")"; };
  if (op == "const") {
    if (g.type == T::Scalar) return "scalarfield(" + number(g.c[0]) + ")";
    auto vec = [&](int at) {
      return "(" + number(g.c[at]) + ", " + number(g.c[at + 1]) + ", " + number(g.c[at + 2]) + ")";
    };
    if (g.type == T::Vector) return "vectorfield(" + vec(0) + ")";
    return "matrixfield((" + vec(0) + ", " + vec(3) + ", " + vec(6) + "))";
  }
  if (op == "cache" || op == "cubiccache" || op == "vcache") {
    if (prelude.find("fuzz_domain") == std::string::npos) prelude += kCachePrelude;
    const std::string read = op == "cache"        ? "cacheread(fuzz_cache)"
                             : op == "cubiccache" ? "cacheread(fuzz_cache, \"cubic\")"
                                                  : "cacheread(fuzz_vcache)";
    return "compose(" + read + ", " + k[0] + ")";
  }
  if (op == "x") return "identity()[" + std::to_string(g.index) + "]";
  if (op == "identity") return "identity()";
  if (op == "add") return infix("+");
  if (op == "sub") return infix("-");
  if (op == "mul" || op == "scale" || op == "matvec" || op == "vecmat" || op == "matmul") return infix("*");
  if (op == "div" || op == "divide") return infix("/");
  if (op == "neg") return "(-" + k[0] + ")";
  if (op == "comp" || op == "row") return k[0] + "[" + std::to_string(g.index) + "]";
  if (op == "entry") return k[0] + "[" + std::to_string(g.index / 3) + "][" + std::to_string(g.index % 3) + "]";
  if (op == "perlin" || op == "worley") return "compose(" + op + "(" + std::to_string(g.index) + "), " + k[0] + ")";
  if (op == "div_v") return "div(" + k[0] + ")";
  if (op == "vec" || op == "mat") return "(" + k[0] + ", " + k[1] + ", " + k[2] + ")";
  return call(op);  // abs sqrt ... select dot length trace det compose cross normalize grad curl outer ...
}

namespace {

// One compiled field, evaluated at single points or over boxes.
struct Compiled {
  explicit Compiled(const std::vector<Field>& roots) : tape(compile(roots)), points(make_point_evaluator(tape)) {}
  std::vector<float> at(const Vec3& p) {
    std::vector<float> v(tape.output_count());
    std::vector<float*> outs;
    for (float& x : v) outs.push_back(&x);
    points->eval(&p.x, &p.y, &p.z, 1, outs.data());
    return v;
  }
  Tape tape;
  std::unique_ptr<PointEvaluator> points;
};

bool same_value(float a, float b) { return a == b || (std::isnan(a) && std::isnan(b)); }

std::string describe(const Vec3& p) { return "(" + number(p.x) + ", " + number(p.y) + ", " + number(p.z) + ")"; }

}  // namespace

// The largest magnitude any subexpression of `g` takes at `p` (infinity if one is NaN
// or infinite). The builders' identities (x*0 = 0, 0/x = 0, x-x = 0) hold for finite
// operands, and ops such as mask() and select() turn a NaN into a finite value, so two
// forms of one expression may differ only where some part of it is not finite.
static bool has_derivative(const Gen& g) {
  if (g.op == "grad" || g.op == "div_v" || g.op == "curl") return true;
  for (const GenRef& k : g.kids)
    if (has_derivative(*k)) return true;
  return false;
}

static float largest_part(const Gen& g, const Vec3& p) {
  std::vector<const Gen*> nodes;
  std::vector<Field> parts;
  std::function<void(const Gen&)> gather = [&](const Gen& n) {
    nodes.push_back(&n);
    parts.push_back(build(n, true));
    for (const GenRef& k : n.kids) gather(*k);
  };
  gather(g);
  Compiled all(parts);
  const std::vector<float> v = all.at(p);
  // Outputs come part by part, each its type's component count.
  std::vector<size_t> first;
  size_t at = 0;
  for (const Gen* n : nodes) {
    first.push_back(at);
    at += size_t(component_count(n->type));
  }
  auto largest = [&](size_t i) {
    float most = 0;
    for (int c = 0; c < component_count(nodes[i]->type); ++c) {
      const float x = v[first[i] + size_t(c)];
      most = std::isfinite(x) ? std::max(most, std::fabs(x)) : INFINITY;
    }
    return most;
  };
  float most = 0;
  for (size_t i = 0; i < nodes.size(); ++i) {
    most = std::max(most, largest(i));
    // A nearly singular matrix's inverse is finite but meaningless (cofactors and
    // determinant are both rounding): such a part counts as unbounded.
    if (nodes[i]->op == "inverse") {
      const float* m = &v[first[i + 1]];
      const double det = double(m[0]) * (double(m[4]) * m[8] - double(m[5]) * m[7]) -
                         double(m[1]) * (double(m[3]) * m[8] - double(m[5]) * m[6]) +
                         double(m[2]) * (double(m[3]) * m[7] - double(m[4]) * m[6]);
      const double scale = largest(i + 1);
      if (!(std::fabs(det) > 1e-3 * scale * scale * scale)) most = INFINITY;
    }
  }
  return most;
}

std::string check_folding(const Gen& g, uint64_t seed) {
  Rng r{seed ^ 0xf01d};
  const Vec3 p(r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1));
  if (!std::isfinite(largest_part(g, p))) return "";
  Compiled folded({build(g)}), open({build(g, true)});
  const std::vector<float> a = folded.at(p), b = open.at(p);
  // Derivatives are built from what is structurally zero: d(a/s) is da/s for a constant
  // s but (da s - a ds)/s^2 for an open one, equal up to rounding. Without derivatives
  // the two forms are the same operations and must give the same bits.
  const double tolerance = has_derivative(g) ? 1e-5 : 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const bool close = std::fabs(double(a[i]) - double(b[i])) <= tolerance * std::fabs(double(b[i]));
    if (!same_value(a[i], b[i]) && !close)
      return "folding: component " + std::to_string(i) + " at " + describe(p) + " is " + number(a[i]) + " folded but " +
             number(b[i]) + " evaluated";
  }
  return "";
}

namespace {

// Sample s of the box centre +- half: its 8 corners first (where interval bounds are
// tight), then random points inside.
Vec3 box_sample(const Vec3& centre, const Vec3& half, int s, Rng& r) {
  Vec3 p;
  for (int a = 0; a < 3; ++a) {
    const float t = s < 8 ? ((s >> a) & 1 ? 1.0f : -1.0f) : r.uniform(-1, 1);
    p[a] = centre[a] + t * half[a];
  }
  return p;
}

// A random box: centre in [-2, 2]^3, half-widths 10^-3 to 10^most_exponent.
struct Box {
  Vec3 centre, half;
  Box(Rng& r, float most_exponent) : centre(r.uniform(-2, 2), r.uniform(-2, 2), r.uniform(-2, 2)) {
    for (int a = 0; a < 3; ++a) half[a] = std::pow(10.0f, r.uniform(-3, most_exponent));
  }
  void bound(BoxEvaluator& ev, Bound* out, Choice* choices = nullptr) const {
    ev.eval({centre.x - half.x, centre.x + half.x}, {centre.y - half.y, centre.y + half.y},
            {centre.z - half.z, centre.z + half.z}, out, choices);
  }
};

}  // namespace

std::string check_bounds(const Gen& g, uint64_t seed) {
  Rng r{seed ^ 0xb0c5};
  const Box box(r, 0);
  const Vec3 &centre = box.centre, &half = box.half;
  Compiled f({build(g)});
  std::vector<Bound> bound(f.tape.output_count());
  box.bound(*make_box_evaluator(f.tape), bound.data());
  for (int s = 0; s < 24; ++s) {
    const Vec3 p = box_sample(centre, half, s, r);
    const std::vector<float> v = f.at(p);
    for (size_t i = 0; i < v.size(); ++i) {
      const bool ok = std::isnan(v[i]) ? bound[i].nan : bound[i].v.lo <= v[i] && v[i] <= bound[i].v.hi;
      if (!ok)
        return "bounds: component " + std::to_string(i) + " is " + number(v[i]) + " at " + describe(p) + ", outside [" +
               number(bound[i].v.lo) + ", " + number(bound[i].v.hi) + "]" + (bound[i].nan ? " (maybe NaN)" : "") +
               " over the box centred at " + describe(centre) + " with half-widths " + describe(half);
    }
  }
  return "";
}

std::string check_pruning(const Gen& g, uint64_t seed) {
  Rng r{seed ^ 0x9a7e};
  const Box box(r, 0.5f);
  const Vec3 &centre = box.centre, &half = box.half;
  Compiled f({build(g)});
  std::vector<Bound> bound(f.tape.output_count());
  std::vector<Choice> choices(f.tape.code.size());
  box.bound(*make_box_evaluator(f.tape), bound.data(), choices.data());
  const Tape pruned = prune(f.tape, choices);
  if (pruned.code.size() > f.tape.code.size())
    return "pruning: the pruned tape is longer (" + std::to_string(pruned.code.size()) +
           " instructions) than the full one";
  const auto ev = make_point_evaluator(pruned);
  for (int s = 0; s < 24; ++s) {
    const Vec3 p = box_sample(centre, half, s, r);
    const std::vector<float> want = f.at(p);
    std::vector<float> got(want.size());
    std::vector<float*> outs;
    for (float& x : got) outs.push_back(&x);
    ev->eval(&p.x, &p.y, &p.z, 1, outs.data());
    if (std::memcmp(want.data(), got.data(), want.size() * sizeof(float)) != 0)
      for (size_t i = 0; i < want.size(); ++i)
        if (std::memcmp(&want[i], &got[i], sizeof(float)) != 0)
          return "pruning: component " + std::to_string(i) + " is " + number(got[i]) + " on the pruned tape, " +
                 number(want[i]) + " on the full one, at " + describe(p) + " in the box centred at " +
                 describe(centre) + " with half-widths " + describe(half);
  }
  return "";
}

std::string check_regions(const Gen& g, uint64_t seed) {
  Rng r{seed ^ 0x9e610};
  // A random lattice, rotated half the time, and a random range of its cells.
  const Vec3 origin(r.uniform(-3, 1), r.uniform(-3, 1), r.uniform(-3, 1));
  Vec3 lengths, orientation;
  std::array<int64_t, 3> cells{};
  for (int a = 0; a < 3; ++a) {
    lengths[a] = std::pow(10.0f, r.uniform(-2, 0.5f));
    cells[size_t(a)] = 1 + r.below(200);
    orientation[a] = r.below(2) ? r.uniform(-3, 3) : 0.0f;
  }
  const Domain lattice = Domain::with_cells(origin, lengths, orientation, cells);
  CellRange range;
  for (int a = 0; a < 3; ++a) {
    range.lo[size_t(a)] = r.below(int(cells[size_t(a)]));
    range.hi[size_t(a)] = range.lo[size_t(a)] + 1 + r.below(int(cells[size_t(a)] - range.lo[size_t(a)]));
  }
  const Sites sites = r.below(2) ? Sites::CellCentres : Sites::WholeCells;
  Compiled f({build(g)});
  const RegionBounds regions(f.tape, lattice, sites);
  const auto boxes = make_box_evaluator(f.tape);
  std::vector<Bound> bound(f.tape.output_count());
  regions.bound(*boxes, range, bound.data());
  for (int s = 0; s < 24; ++s) {
    // Points as consumers compute them: cell centres (corner cells first), or positions
    // of the cells' volume through to_world.
    Vec3 p;
    if (sites == Sites::CellCentres) {
      int64_t c[3];
      for (int a = 0; a < 3; ++a)
        c[a] = s < 8 ? ((s >> a) & 1 ? range.hi[size_t(a)] - 1 : range.lo[size_t(a)])
                     : range.lo[size_t(a)] + r.below(int(range.extent(a)));
      p = lattice.cell_center(c[0], c[1], c[2]);
    } else {
      Vec3 local;
      for (int a = 0; a < 3; ++a) {
        const float t = s < 8 ? float((s >> a) & 1) : r.uniform(0, 1);
        local[a] = (float(range.lo[size_t(a)]) + t * float(range.extent(a))) * lattice.cell_size()[a];
      }
      p = lattice.to_world(local);
    }
    if (!regions.box(range).contains(p)) return "regions: the point " + describe(p) + " lies outside its region's box";
    const std::vector<float> v = f.at(p);
    for (size_t i = 0; i < v.size(); ++i) {
      const bool ok = std::isnan(v[i]) ? bound[i].nan : bound[i].v.lo <= v[i] && v[i] <= bound[i].v.hi;
      if (!ok)
        return "regions: component " + std::to_string(i) + " is " + number(v[i]) + " at " + describe(p) +
               ", outside the region's [" + number(bound[i].v.lo) + ", " + number(bound[i].v.hi) + "]" +
               (bound[i].nan ? " (maybe NaN)" : "") + " over cells " + std::to_string(range.lo[0]) + ".." +
               std::to_string(range.hi[0]) + " of " + lattice.describe();
    }
  }
  return "";
}

namespace {

// Whether every leaf is differentiated no further than it differentiates exactly
// (field/leaf.h): caches to order 1, noise to 2. Beyond that the derivative pass takes
// differences a cell or a lattice step wide, by design, which fine differences need
// not match. `depth` counts the derivatives applied above `g`.
bool derivatives_exact(const Gen& g, int depth) {
  // A linear cache's gradient jumps at every cell face; composed with a position that
  // sweeps many cells across a stencil, differences average the jumps. Cubic caches
  // are smooth (C1), and checked.
  if (g.op == "cache" || g.op == "vcache") return false;
  if (g.op == "cubiccache") {
    if (depth > 1) return false;
  } else if (g.op == "perlin" || g.op == "worley") {
    if (depth > 2) return false;
  }
  const int below = depth + (g.op == "grad" || g.op == "div_v" || g.op == "curl" ? 1 : 0);
  for (const GenRef& k : g.kids)
    if (!derivatives_exact(*k, below)) return false;
  return true;
}

}  // namespace

std::string check_gradient(const Gen& g, uint64_t seed) {
  if (g.type == T::Matrix || !derivatives_exact(g, 1)) return "";
  Rng r{seed ^ 0x9bad};
  const Field f = build(g);
  Compiled c({f, grad(f)});
  const int nc = component_count(g.type);
  for (int s = 0; s < 4; ++s) {
    const Vec3 p(r.uniform(-1.5f, 1.5f), r.uniform(-1.5f, 1.5f), r.uniform(-1.5f, 1.5f));
    // Differences of ill-conditioned parts (the inverse of a nearly singular matrix)
    // measure rounding, not the derivative.
    if (!(largest_part(g, p) < 1e4f)) continue;
    const std::vector<float> v = c.at(p);
    for (int comp = 0; comp < nc; ++comp)
      for (int axis = 0; axis < 3; ++axis) {
        // grad(s)[i] = ds/dx_i; grad(v)[i][j] = dv_j/dx_i (field/field.h).
        const float exact = v[size_t(nc + (nc == 1 ? axis : 3 * axis + comp))];
        // Fourth-order central differences at four steps; trusted only where they agree
        // (no kink, cell face or branch change inside the stencil).
        auto diff = [&](float h) {
          auto at = [&](float t) {
            Vec3 q = p;
            q[axis] += t;
            return double(c.at(q)[size_t(comp)]);
          };
          return (-at(2 * h) + 8 * at(h) - 8 * at(-h) + at(-2 * h)) / (12.0 * double(h));
        };
        const double d1 = diff(1e-2f), d2 = diff(5e-3f), d3 = diff(2.5e-3f), d4 = diff(1.25e-3f);
        const double tol = 1e-3 * (1 + std::fabs(d2));
        // (Written so that a NaN anywhere in a stencil skips the point.)
        if (!(std::fabs(v[size_t(comp)]) < 1e3) || !std::isfinite(exact) || !(std::fabs(d1 - d2) <= tol) ||
            !(std::fabs(d2 - d3) <= tol) || !(std::fabs(d3 - d4) <= tol))
          continue;
        if (std::fabs(double(exact) - d3) > 1e-2 * (1 + std::fabs(d3)))
          return "gradient: d(component " + std::to_string(comp) + ")/d(axis " + std::to_string(axis) + ") at " +
                 describe(p) + " is " + number(exact) + " exactly but " + number(float(d3)) + " by differences";
      }
  }
  return "";
}

namespace {

// Every way to make `g` one step smaller: a node replaced by one of its operands of
// the same type, or by a constant.
void smaller(const GenRef& g, std::vector<GenRef>& out) {
  for (const GenRef& k : g->kids)
    if (k->type == g->type) out.push_back(k);
  if (g->op != "const") {
    auto c = std::make_shared<Gen>();
    c->op = "const";
    c->type = g->type;
    for (int i = 0; i < component_count(g->type); ++i) c->c[i] = 1;
    out.push_back(c);
  }
  for (size_t i = 0; i < g->kids.size(); ++i) {
    std::vector<GenRef> kid_options;
    smaller(g->kids[i], kid_options);
    for (const GenRef& k : kid_options) {
      auto copy = std::make_shared<Gen>(*g);
      copy->kids[i] = k;
      out.push_back(copy);
    }
  }
}

size_t node_count(const Gen& g) {
  size_t n = 1;
  for (const GenRef& k : g.kids) n += node_count(*k);
  return n;
}

}  // namespace

GenRef minimise(const GenRef& g, Check check, uint64_t seed) {
  GenRef best = g;
  for (int round = 0; round < 200; ++round) {
    std::vector<GenRef> options;
    smaller(best, options);
    bool shrunk = false;
    for (const GenRef& o : options)
      if (node_count(*o) < node_count(*best) && !check(*o, seed).empty()) {
        best = o;
        shrunk = true;
        break;
      }
    if (!shrunk) break;
  }
  return best;
}

Tally run_fuzz(uint64_t seed, uint64_t count, std::string& report, int most_reports, bool gradients) {
  Tally tally;
  const Check checks[] = {check_folding, check_bounds, check_gradient, check_regions, check_pruning};
  const char* names[] = {"folding", "bounds", "gradient", "regions", "pruning"};
  for (uint64_t i = 0; i < count; ++i) {
    const uint64_t s = seed * 1000003ull + i;
    const T type = T(i % 3);
    const GenRef g = random_expression(s, type, 2 + int(i % 24));
    ++tally.expressions;
    for (size_t k = 0; k < std::size(checks); ++k) {
      if (!gradients && checks[k] == check_gradient) continue;
      const std::string why = checks[k](*g, s);
      if (why.empty()) continue;
      ++tally.failures;
      if (tally.failures > uint64_t(most_reports)) continue;
      const GenRef small = minimise(g, checks[k], s);
      std::string prelude;
      const std::string expr = felt_source(*small, prelude);
      report += std::string("--- ") + names[k] + " check, expression " + std::to_string(i) + " of seed " +
                std::to_string(seed) + ": " + checks[k](*small, s) + "\n" + prelude + field_type_name(small->type) +
                " f = " + expr + ";\n";
    }
  }
  return tally;
}

Tally run_compiled(uint64_t seed, uint64_t count, std::string& report) {
  Tally tally;
  std::vector<GenRef> gens;
  std::vector<Field> roots;
  for (uint64_t i = 0; i < count; ++i) {
    const uint64_t s = seed * 1000003ull + i;
    gens.push_back(random_expression(s, T(i % 3), 2 + int(i % 24)));
    roots.push_back(build(*gens.back()));
  }
  tally.expressions = count;
  const Tape tape = compile(roots);
  std::string why;
  const auto kernel = compile_kernel(tape, &why);
  if (!kernel) {
    ++tally.failures;
    report += "--- compiled: no kernel: " + why + "\n";
    return tally;
  }
  Rng r{seed ^ 0xc0de};
  std::vector<float> x, y, z;
  for (const float v : {0.0f, -0.0f, 1.0f, -1.0f, INFINITY, NAN}) x.push_back(v), y.push_back(-v), z.push_back(v);
  for (int i = 0; i < 64; ++i)
    x.push_back(r.uniform(-3, 3)), y.push_back(r.uniform(-3, 3)), z.push_back(r.uniform(-3, 3));
  const size_t n = x.size();
  std::vector<float> want(tape.output_count() * n), got(want.size());
  std::vector<float*> wo, go;
  for (size_t k = 0; k < tape.output_count(); ++k) wo.push_back(want.data() + k * n), go.push_back(got.data() + k * n);
  BatchEvaluator(tape).eval(x.data(), y.data(), z.data(), n, wo.data());  // the interpreter, whatever FELT_BACKEND says
  make_compiled_evaluator(tape, kernel)->eval(x.data(), y.data(), z.data(), n, go.data());
  size_t component = 0;
  for (size_t e = 0; e < gens.size(); ++e) {
    const size_t width = size_t(component_count(tape.root_types[e]));
    size_t differ = SIZE_MAX;
    for (size_t q = component * n; q < (component + width) * n && differ == SIZE_MAX; ++q)
      if (!same_value(want[q], got[q])) differ = q;  // any NaN for a NaN: see field/compiled.h
    component += width;
    if (differ == SIZE_MAX) continue;
    if (++tally.failures > 3) continue;
    std::string prelude;
    const std::string expr = felt_source(*gens[e], prelude);
    report += "--- compiled backend, expression " + std::to_string(e) + " of seed " + std::to_string(seed) +
              ": component " + std::to_string(differ / n) + " is " + number(got[differ]) + ", the interpreter's " +
              number(want[differ]) + ", at " + describe(Vec3(x[differ % n], y[differ % n], z[differ % n])) + "\n" +
              prelude + field_type_name(gens[e]->type) + " f = " + expr + ";\n";
  }
  return tally;
}

}  // namespace felt::fuzz
