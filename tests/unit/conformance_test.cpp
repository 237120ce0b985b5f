// The conformance table: every field op once, with an independent double-precision
// reference, checked against each evaluator: the batch tape (random inputs and edge
// cases), constant folding (the same op on constant inputs), exact derivatives, the
// interval evaluator (its bounds over a box contain the batch value at every point), and
// the other backends against the interpreter's bits (compiled kernels, pruned tapes).
//
// Documented edge-case behaviour (IEEE unless stated):
//   sqrt(x<0) = NaN, log(0) = -inf, log(x<0) = NaN, x/0 = +-inf, 0/0 = NaN,
//   pow follows C pow (pow(-8, 1/3) = NaN, pow(0, -1) = inf, pow(x, 0) = 1),
//   mask(x) = 1 for x >= 0 (so mask(-0) = 1) and 0 for NaN, sign(0) = sign(NaN) = 0,
//   min/max return their first argument when either is NaN,
//   clamp(x, lo, hi) = min(max(x, lo), hi) (so hi wins when lo > hi),
//   select(c, a, b) = c >= 0 ? a : b (NaN picks b),
//   acos and asin are NaN outside [-1, 1], floor(-0) = -0, atan2 follows C (atan2(0, 0) = 0),
//   mod(a, b) = a - b floor(a / b) (so mod(-1, 3) = 2; NaN for b = 0 or infinite a).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

#include "field/compiled.h"
#include "field/eval_batch.h"
#include "field/eval_interval.h"
#include "field/field.h"
#include "field/prune.h"
#include "grid/cache.h"
#include "math/hash_rng.h"
#include "noise/noise_fields.h"
#include "test_util.h"
#include "util/cpu.h"

namespace felt {
namespace {

using test::Probe;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct OpCase {
  const char* name;
  std::function<Field(const Field&, const Field&, const Field&)> build;
  std::function<double(double, double, double)> reference;
  float lo, hi;                              // random inputs in [lo, hi]^3
  std::vector<std::array<double, 4>> edges;  // (a, b, c) -> expected
  bool differentiable = true;
};

const std::vector<OpCase>& table() {
  static const std::vector<OpCase> t = {
      {"add",
       [](auto& a, auto& b, auto&) { return a + b; },
       [](double a, double b, double) { return a + b; },
       -9,
       9,
       {{kInf, -kInf, 0, kNaN}}},
      {"sub",
       [](auto& a, auto& b, auto&) { return a - b; },
       [](double a, double b, double) { return a - b; },
       -9,
       9,
       {{kInf, kInf, 0, kNaN}}},
      {"neg",
       [](auto& a, auto&, auto&) { return -a; },
       [](double a, double, double) { return -a; },
       -9,
       9,
       {{0, 0, 0, -0.0}}},
      {"mul",
       [](auto& a, auto& b, auto&) { return a * b; },
       [](double a, double b, double) { return a * b; },
       -9,
       9,
       {{1e30, 1e30, 0, kInf}}},
      {"div",
       [](auto& a, auto& b, auto&) { return a / b; },
       [](double a, double b, double) { return a / b; },
       0.5,
       4,
       {{1, 0, 0, kInf}, {-1, 0, 0, -kInf}, {0, 0, 0, kNaN}}},
      {"abs",
       [](auto& a, auto&, auto&) { return abs(a); },
       [](double a, double, double) { return std::fabs(a); },
       -9,
       9,
       {{-0.0, 0, 0, 0}, {-kInf, 0, 0, kInf}},
       false},
      {"sqrt",
       [](auto& a, auto&, auto&) { return sqrt(a); },
       [](double a, double, double) { return std::sqrt(a); },
       0.1,
       9,
       {{-1, 0, 0, kNaN}, {0, 0, 0, 0}, {kInf, 0, 0, kInf}}},
      {"exp",
       [](auto& a, auto&, auto&) { return exp(a); },
       [](double a, double, double) { return std::exp(a); },
       -5,
       5,
       {{-kInf, 0, 0, 0}, {100, 0, 0, kInf}}},
      {"log",
       [](auto& a, auto&, auto&) { return log(a); },
       [](double a, double, double) { return std::log(a); },
       0.1,
       9,
       {{0, 0, 0, -kInf}, {-1, 0, 0, kNaN}}},
      {"sin",
       [](auto& a, auto&, auto&) { return sin(a); },
       [](double a, double, double) { return std::sin(a); },
       -6,
       6,
       {{0, 0, 0, 0}}},
      {"cos",
       [](auto& a, auto&, auto&) { return cos(a); },
       [](double a, double, double) { return std::cos(a); },
       -6,
       6,
       {{0, 0, 0, 1}}},
      {"acos",
       [](auto& a, auto&, auto&) { return acos(a); },
       [](double a, double, double) { return std::acos(a); },
       -0.95,
       0.95,
       {{1, 0, 0, 0}, {-1, 0, 0, 3.14159274}, {1.5, 0, 0, kNaN}, {-kInf, 0, 0, kNaN}}},
      {"asin",
       [](auto& a, auto&, auto&) { return asin(a); },
       [](double a, double, double) { return std::asin(a); },
       -0.95,
       0.95,
       {{0, 0, 0, 0}, {1, 0, 0, 1.57079637}, {-1.5, 0, 0, kNaN}}},
      {"tan",
       [](auto& a, auto&, auto&) { return tan(a); },
       [](double a, double, double) { return std::tan(a); },
       -1.4,
       1.4,
       {{0, 0, 0, 0}, {kInf, 0, 0, kNaN}}},
      {"floor",
       [](auto& a, auto&, auto&) { return floor(a); },
       [](double a, double, double) { return std::floor(a); },
       -9,
       9,
       {{-0.5, 0, 0, -1}, {2, 0, 0, 2}, {-0.0, 0, 0, 0}, {kNaN, 0, 0, kNaN}, {-kInf, 0, 0, -kInf}}},
      {"atan2",
       [](auto& a, auto& b, auto&) { return atan2(a, b); },
       [](double a, double b, double) { return std::atan2(a, b); },
       -9,
       9,
       {{0, 0, 0, 0},
        {1, 0, 0, 1.57079637},
        {0, -1, 0, 3.14159274},
        {-1, -1, 0, -2.3561945},
        {kInf, 1, 0, 1.57079637}}},
      {"mod",
       [](auto& a, auto& b, auto&) { return mod(a, b); },
       [](double a, double b, double) { return a - b * std::floor(a / b); },
       -9,
       9,
       {{5.5, 2, 0, 1.5}, {-1, 3, 0, 2}, {-5.5, -2, 0, -1.5}, {1, 0, 0, kNaN}, {kInf, 2, 0, kNaN}}},
      {"sign",
       [](auto& a, auto&, auto&) { return sign(a); },
       [](double a, double, double) { return a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0); },
       -9,
       9,
       {{0, 0, 0, 0}, {kNaN, 0, 0, 0}, {-1e-30, 0, 0, -1}}},
      {"mask",
       [](auto& a, auto&, auto&) { return mask(a); },
       [](double a, double, double) { return a >= 0 ? 1.0 : 0.0; },
       -9,
       9,
       {{0, 0, 0, 1}, {-0.0, 0, 0, 1}, {kNaN, 0, 0, 0}, {-1e-30, 0, 0, 0}}},
      {"pow",
       [](auto& a, auto& b, auto&) { return pow(a, b); },
       [](double a, double b, double) { return std::pow(a, b); },
       0.2,
       3,
       {{-8, 1.0 / 3, 0, kNaN}, {0, -1, 0, kInf}, {-2, 3, 0, -8}, {kNaN, 0, 0, 1}}},
      {"min",
       [](auto& a, auto& b, auto&) { return min(a, b); },
       [](double a, double b, double) { return b < a ? b : a; },
       -9,
       9,
       {{kNaN, 1, 0, kNaN}, {1, kNaN, 0, 1}}},
      {"max",
       [](auto& a, auto& b, auto&) { return max(a, b); },
       [](double a, double b, double) { return b > a ? b : a; },
       -9,
       9,
       {{kNaN, 1, 0, kNaN}, {1, kNaN, 0, 1}}},
      {"clamp",
       [](auto& a, auto& b, auto& c) { return clamp(a, b, c); },
       [](double a, double b, double c) {
         const double m = b > a ? b : a;
         return c < m ? c : m;
       },
       -9,
       9,
       {{5, 0, 1, 1}, {-5, 0, 1, 0}, {0.5, 2, 1, 1}}},
      {"select",
       [](auto& a, auto& b, auto& c) { return select(a, b, c); },
       [](double a, double b, double c) { return a >= 0 ? b : c; },
       -9,
       9,
       {{0, 1, 2, 1}, {kNaN, 1, 2, 2}}},
      {"dot",
       [](auto& a, auto& b, auto& c) { return make_vector(a, b, c) * make_vector(c, a, b); },
       [](double a, double b, double c) { return a * c + b * a + c * b; },
       -3,
       3,
       {}},
      {"length",
       [](auto& a, auto& b, auto& c) { return length(make_vector(a, b, c)); },
       [](double a, double b, double c) { return std::sqrt(a * a + b * b + c * c); },
       -3,
       3,
       {{0, 0, 0, 0}}},
      {"normalize_y",
       [](auto& a, auto& b, auto& c) { return component(normalize(make_vector(a, b, c)), 1); },
       [](double a, double b, double c) { return b / std::sqrt(a * a + b * b + c * c); },
       -3,
       3,
       {{0, 0, 0, kNaN}}},
      {"cross_z",
       [](auto& a, auto& b, auto& c) {
         return component(cross(make_vector(a, b, c), make_vector(c, Field(1.0f), a)), 2);
       },
       [](double a, double b, double c) { return a * 1 - b * c; },
       -3,
       3,
       {}},
      {"outer_01",
       [](auto& a, auto& b, auto& c) { return component(outer(make_vector(a, b, c), make_vector(c, b, a)), 0, 1); },
       [](double a, double b, double) { return a * b; },
       -3,
       3,
       {}},
      {"matvec_1",
       [](auto& a, auto& b, auto& c) {
         const Field m = make_matrix(make_vector(a, b, c), make_vector(b, c, a), make_vector(c, a, b));
         return component(m * make_vector(Field(1.0f), Field(2.0f), Field(3.0f)), 1);
       },
       [](double a, double b, double c) { return b + 2 * c + 3 * a; },
       -3,
       3,
       {}},
      {"vecmat_1",
       [](auto& a, auto& b, auto& c) {
         const Field m = make_matrix(make_vector(a, b, c), make_vector(b, b, a), make_vector(c, a, c));
         return component(make_vector(Field(1.0f), Field(2.0f), Field(3.0f)) * m, 1);
       },
       [](double a, double b, double) { return b + 2 * b + 3 * a; },
       -3,
       3,
       {}},
      {"matmul_trace",
       [](auto& a, auto& b, auto& c) {
         const Field m = make_matrix(make_vector(a, b, Field(0.0f)), make_vector(Field(0.0f), c, a),
                                     make_vector(b, Field(1.0f), c));
         return trace(m * transpose(m));
       },
       [](double a, double b, double c) { return (a * a + b * b) + (c * c + a * a) + (b * b + 1 + c * c); },
       -3,
       3,
       {}},
      {"det",
       [](auto& a, auto& b, auto& c) {
         return det(make_matrix(make_vector(a, b, Field(1.0f)), make_vector(Field(0.0f), c, a),
                                make_vector(b, Field(2.0f), c)));
       },
       [](double a, double b, double c) { return a * (c * c - 2 * a) - b * (0 * c - a * b) + 1 * (0 * 2 - c * b); },
       -3,
       3,
       {}},
      {"inverse_12",
       [](auto& a, auto& b, auto& c) {
         return component(inverse(make_matrix(make_vector(Field(4.0f) + a, b, Field(1.0f)),
                                              make_vector(Field(0.0f), Field(4.0f) + c, a),
                                              make_vector(b, Field(2.0f), Field(5.0f) + c))),
                          1, 2);
       },
       [](double a, double b, double c) {
         Mat3 m =
             Mat3::from_rows({float(4 + a), float(b), 1}, {0, float(4 + c), float(a)}, {float(b), 2, float(5 + c)});
         return double(m.inverse().m[1][2]);
       },
       -1,
       1,
       {}},
  };
  return t;
}

bool same(double want, float got, double rel) {
  if (std::isnan(want)) return std::isnan(got);
  if (std::isinf(want)) return double(got) == want;
  return std::fabs(double(got) - want) <= rel * std::max(1.0, std::fabs(want));
}

TEST(Conformance, BatchEvaluatorMatchesReferenceAtRandomInputs) {
  const Field x0 = component(identity(), 0), x1 = component(identity(), 1), x2 = component(identity(), 2);
  for (const OpCase& op : table()) {
    Probe p(op.build(x0, x1, x2));
    for (const Vec3& q : test::random_points(200, op.lo, op.hi, 31)) {
      const double want = op.reference(q.x, q.y, q.z);
      EXPECT_TRUE(same(want, p.s(q), 2e-6))
          << op.name << "(" << q.x << ", " << q.y << ", " << q.z << ") = " << p.s(q) << ", reference " << want;
    }
  }
}

TEST(Conformance, EdgeCasesBehaveAsDocumentedInTapeAndConstantFolding) {
  const Field x0 = component(identity(), 0), x1 = component(identity(), 1), x2 = component(identity(), 2);
  for (const OpCase& op : table()) {
    Probe p(op.build(x0, x1, x2));
    for (const auto& e : op.edges) {
      const Vec3 q{float(e[0]), float(e[1]), float(e[2])};
      EXPECT_TRUE(same(e[3], p.s(q), 1e-6)) << op.name << " tape at (" << e[0] << ", " << e[1] << ", " << e[2]
                                            << ") = " << p.s(q) << ", documented " << e[3];
      // The same op on constants is folded while building; it must agree.
      const Field folded = op.build(Field(q.x), Field(q.y), Field(q.z));
      const float v = evaluate(folded, {0, 0, 0}).scalar();
      EXPECT_TRUE(same(e[3], v, 1e-6)) << op.name << " folded = " << v << ", documented " << e[3];
    }
  }
}

TEST(Conformance, ConstantFoldingMatchesTapeAtRandomInputs) {
  const Field x0 = component(identity(), 0), x1 = component(identity(), 1), x2 = component(identity(), 2);
  for (const OpCase& op : table()) {
    Probe p(op.build(x0, x1, x2));
    for (const Vec3& q : test::random_points(20, op.lo, op.hi, 37)) {
      const float folded = evaluate(op.build(Field(q.x), Field(q.y), Field(q.z)), {0, 0, 0}).scalar();
      EXPECT_TRUE(same(p.s(q), folded, 2e-6)) << op.name;
    }
  }
}

TEST(Conformance, ExactDerivativesMatchReferenceFiniteDifferences) {
  const Field x0 = component(identity(), 0), x1 = component(identity(), 1), x2 = component(identity(), 2);
  for (const OpCase& op : table()) {
    if (!op.differentiable) continue;
    Probe g(grad(op.build(x0, x1, x2)));
    for (const Vec3& q : test::random_points(50, op.lo, op.hi, 41)) {
      const Vec3 exact = g.v(q);
      for (int axis = 0; axis < 3; ++axis) {
        auto f = [&](double t) {
          double a[3] = {q.x, q.y, q.z};
          a[axis] += t;
          return op.reference(a[0], a[1], a[2]);
        };
        auto fd = [&](double h) { return (-f(2 * h) + 8 * f(h) - 8 * f(-h) + f(-2 * h)) / (12 * h); };
        const double d1 = fd(1e-3), d2 = fd(5e-4);
        if (std::fabs(d1 - d2) > 1e-6 * (1 + std::fabs(d1))) continue;  // a kink of min/max/clamp/select
        EXPECT_TRUE(same(d2, exact[axis], 1e-4))
            << op.name << " d/dx" << axis << " = " << exact[axis] << ", reference " << d2;
      }
    }
  }
}

TEST(Conformance, DerivativesOfStepsAndAbsAreDocumented) {
  // mask, sign and comparisons have zero gradient; abs has sign * grad.
  const Field x0 = component(identity(), 0);
  EXPECT_TRUE(grad(mask(x0)).node()->is_constant() || evaluate(grad(mask(x0)), {1, 0, 0}).vector() == Vec3(0, 0, 0));
  EXPECT_EQ(evaluate(grad(sign(x0)), {1, 0, 0}).vector(), Vec3(0, 0, 0));
  EXPECT_EQ(evaluate(grad(abs(x0)), {-2, 0, 0}).vector(), Vec3(-1, 0, 0));
  EXPECT_EQ(evaluate(grad(abs(x0)), {0, 0, 0}).vector(), Vec3(0, 0, 0));
}

// Checks that `f`'s interval bounds over random boxes in [lo, hi]^3 (and over the
// degenerate boxes of `points`) contain the batch evaluator's value at points inside.
void expect_bounds_contain_values(const Field& f, float lo, float hi, const std::vector<Vec3>& points,
                                  const std::string& name) {
  const Tape prog = compile({f});
  IntervalEvaluator iv(prog);
  BatchEvaluator ev(prog);
  auto check_box = [&](const Interval box[3], const std::vector<Vec3>& inside) {
    Bound b;
    iv.eval(box[0], box[1], box[2], &b);
    for (const Vec3& q : inside) {
      float v;
      float* o = &v;
      ev.eval(&q.x, &q.y, &q.z, 1, &o);
      if (std::isnan(v)) {
        EXPECT_TRUE(b.nan) << name << ": NaN at (" << q.x << ", " << q.y << ", " << q.z << ") not flagged";
      } else {
        EXPECT_TRUE(b.v.lo <= v && v <= b.v.hi) << name << ": " << v << " at (" << q.x << ", " << q.y << ", " << q.z
                                                << ") outside [" << b.v.lo << ", " << b.v.hi << "]";
      }
    }
  };
  uint32_t seed = 7;
  auto u = [&] { return unit_float(hash32(seed++, 0x1234u)); };
  for (int t = 0; t < 120; ++t) {
    Interval box[3];
    // Widths from a point to the whole range, so both tight and loose bounds are tried.
    const float scale = t % 4 == 0 ? 0.0f : (t % 4 == 1 ? 0.01f : (t % 4 == 2 ? 0.2f : 1.0f));
    for (auto& a : box) {
      const float c = lo + (hi - lo) * u(), w = (hi - lo) * scale * u();
      a = Interval(std::max(lo, c - w), std::min(hi, c + w));
    }
    std::vector<Vec3> inside;
    for (int k = 0; k < 24; ++k) {
      const int corner = k < 8 ? k : -1;
      auto at = [&](int axis) {
        const Interval& a = box[axis];
        if (corner >= 0) return (corner >> axis) & 1 ? a.hi : a.lo;
        return a.lo + (a.hi - a.lo) * u();
      };
      inside.push_back({at(0), at(1), at(2)});
    }
    check_box(box, inside);
  }
  for (const Vec3& q : points) {
    const Interval box[3] = {Interval(q.x), Interval(q.y), Interval(q.z)};
    check_box(box, {q});
  }
}

TEST(Conformance, IntervalBoundsContainEveryValue) {
  const Field x0 = component(identity(), 0), x1 = component(identity(), 1), x2 = component(identity(), 2);
  for (const OpCase& op : table()) {
    std::vector<Vec3> edges;
    for (const auto& e : op.edges) edges.push_back({float(e[0]), float(e[1]), float(e[2])});
    const Field f = op.build(x0, x1, x2);
    expect_bounds_contain_values(f, op.lo, op.hi, edges, op.name);
    // Wider ranges reach the ops' singular and negative regions too.
    expect_bounds_contain_values(f, -20, 20, {}, std::string(op.name) + " (wide)");
  }
  // Powers of negative bases with integer exponents, as x^2 and x^3 are written.
  for (float e : {2.0f, 3.0f, -1.0f, -2.0f, 0.0f, 0.5f})
    expect_bounds_contain_values(pow(x0, Field(e)), -3, 3, {{0, 0, 0}}, "pow(x, " + std::to_string(e) + ")");
  // A base whose bound is [0, 0] may be -0: pow(-0, -0.5) is +inf, pow(-0, -1) is -inf,
  // so no corner bounds it (the random-graph fuzzer's regions check found this).
  const Field negative_zero = Field(-1.0f) * (x0 - x0 + Field(0.0f));
  const Tape t = compile({pow(negative_zero, x1)});
  Bound b;
  make_box_evaluator(t)->eval(Interval(1, 2), Interval(-1, 1), Interval(0, 1), &b);
  for (const float y : {-1.0f, -0.5f, 0.5f, 1.0f}) {
    const float v = evaluate(pow(negative_zero, x1), Vec3(1.5f, y, 0)).scalar();
    EXPECT_TRUE(b.v.lo <= v && v <= b.v.hi) << "pow(-0, " << y << ") = " << v;
  }
}

TEST(Conformance, IntervalBoundsOfNoiseAndCachesContainEveryValue) {
  const Field x = identity();
  expect_bounds_contain_values(perlin(3), -40, 40, {}, "perlin");
  // Boxes within a few lattice cells get Perlin's own per-cell bounds: check them closely.
  expect_bounds_contain_values(perlin(3), -2.5f, 2.5f, {{0, 0, 0}, {1, 2, -1}}, "perlin (cells)");
  expect_bounds_contain_values(perlin(0) * Field(2.0f) + perlin(9), 250, 260, {}, "perlin (wrap at 256)");
  expect_bounds_contain_values(worley(5), -40, 40, {}, "worley");
  expect_bounds_contain_values(abs(fractal_sum(perlin(), 4, 1.3f, 2, 0.5f)) - length(x), -4, 4, {}, "pyroclastic");
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0.3f, -0.2f, 0.5f}, {0.1f, 0.1f, 0.1f});
  const Field wavy = sin(Field(3.0f) * component(x, 0)) * cos(Field(2.0f) * component(x, 1)) - length(x);
  const GridRef g = sample_to_grid(wavy, d, -5.0f);
  expect_bounds_contain_values(grid_field(g), -1.6f, 1.6f, {}, "linear cache");
  expect_bounds_contain_values(grid_field(g, Interpolation::Cubic), -1.6f, 1.6f, {}, "cubic cache");
  const GridRef v = sample_to_grid(make_vector(wavy, component(x, 2), Field(1.0f)), d);
  expect_bounds_contain_values(component(grid_field(v), 0) + component(grid_field(v), 1), -1.6f, 1.6f, {},
                               "vector cache");
  const GridRef vb = sample_to_grid(make_vector(wavy, component(x, 2), Field(1.0f)), d, Vec3(2, -3, 0.5f));
  expect_bounds_contain_values(component(grid_field(vb), 0) - component(grid_field(vb), 1), -5, 5, {},
                               "vector background");
  auto periodic = std::make_shared<GridData>(d, 1, 0.0f);
  std::copy(g->data(), g->data() + g->value_count(), periodic->mutable_data());
  periodic->set_outside(Outside::Periodic);
  expect_bounds_contain_values(grid_field(periodic, Interpolation::Cubic), -5, 5, {}, "periodic cache");
  // Extrapolating caches: boxes inside, across and far beyond the cells.
  for (Interpolation interp : {Interpolation::Linear, Interpolation::Cubic}) {
    const GridRef e = sample_to_grid(wavy, d, 0.0f, Outside::Extrapolate);
    expect_bounds_contain_values(grid_field(e, interp), -1.6f, 1.6f, {}, "extrapolating cache");
    expect_bounds_contain_values(grid_field(e, interp), -6, 6, {}, "extrapolating cache (wide)");
  }
  // Composition: a cache read at positions moved by another cache.
  expect_bounds_contain_values(compose(grid_field(g), x - Field(0.3f) * grid_field(v)), -1.6f, 1.6f, {},
                               "advected cache");
}

// Every backend gives the interpreter's bits over the table: the compiled backend
// (field/compiled.h: except which NaN a NaN is) and tapes pruned for boxes (field/prune.h:
// every bit). All ops are one tape of many outputs, at every op's random inputs and
// edges.
class ConformanceBackends : public test::ScratchTest {
 protected:
  void SetUp() override {
    ScratchTest::SetUp();
    setenv("FELT_KERNEL_CACHE", (dir_ / "kernels").c_str(), 1);
  }
  void TearDown() override {
    unsetenv("FELT_KERNEL_CACHE");
    ScratchTest::TearDown();
  }
  // The table's ops as one tape, and the points: each op's random inputs and edges.
  void SetUpTable() {
    const Field x0 = component(identity(), 0), x1 = component(identity(), 1), x2 = component(identity(), 2);
    std::vector<Field> fields;
    for (const OpCase& op : table()) {
      fields.push_back(op.build(x0, x1, x2));
      for (const Vec3& q : test::random_points(200, op.lo, op.hi, 41)) add(q);
      for (const auto& e : op.edges) add(Vec3(float(e[0]), float(e[1]), float(e[2])));
    }
    tape_ = compile(fields);
  }
  void add(const Vec3& q) { x_.push_back(q.x), y_.push_back(q.y), z_.push_back(q.z); }
  std::vector<float> run(PointEvaluator& ev, const Tape& tape, size_t first, size_t n) {
    std::vector<float> out(tape.output_count() * n);
    std::vector<float*> outs;
    for (size_t k = 0; k < tape.output_count(); ++k) outs.push_back(out.data() + k * n);
    ev.eval(x_.data() + first, y_.data() + first, z_.data() + first, n, outs.data());
    return out;
  }
  const char* op_name(size_t output) const { return table()[output].name; }
  Tape tape_;
  std::vector<float> x_, y_, z_;
};

TEST_F(ConformanceBackends, CompiledKernelsGiveTheInterpretersBits) {
  SetUpTable();
  std::string why;
  const auto kernel = compile_kernel(tape_, &why);
  ASSERT_TRUE(kernel) << why;
  BatchEvaluator interp(tape_);
  const auto compiled = make_compiled_evaluator(tape_, kernel);
  const size_t n = x_.size();
  const std::vector<float> want = run(interp, tape_, 0, n), got = run(*compiled, tape_, 0, n);
  for (size_t i = 0; i < want.size(); ++i)
    ASSERT_TRUE(std::memcmp(&want[i], &got[i], 4) == 0 || (std::isnan(want[i]) && std::isnan(got[i])))
        << op_name(i / n) << "(" << x_[i % n] << ", " << y_[i % n] << ", " << z_[i % n] << "): compiled " << got[i]
        << ", interpreter " << want[i];
}

// The interpreter's loops at AVX2 width (field/eval_batch.cpp) against the baseline's,
// over whole batches and short ones (their vector epilogues).
TEST_F(ConformanceBackends, TheInterpreterGivesTheSameBitsAtEveryWidth) {
  SetUpTable();
  set_simd_limit(Simd::Scalar);
  BatchEvaluator baseline(tape_);
  set_simd_limit(Simd::Avx512);
  BatchEvaluator widest(tape_);
  for (const size_t n : {x_.size(), size_t(1), size_t(13), size_t(133)}) {
    const std::vector<float> want = run(baseline, tape_, 0, n), got = run(widest, tape_, 0, n);
    for (size_t i = 0; i < want.size(); ++i)
      ASSERT_TRUE(std::memcmp(&want[i], &got[i], 4) == 0 || (std::isnan(want[i]) && std::isnan(got[i])))
          << op_name(i / n) << "(" << x_[i % n] << ", " << y_[i % n] << ", " << z_[i % n] << "), " << n
          << " points: widest " << got[i] << ", baseline " << want[i];
  }
}

TEST_F(ConformanceBackends, TapesPrunedForABoxGiveTheFullTapesBitsInIt) {
  SetUpTable();
  BatchEvaluator full(tape_);
  const auto bounds = make_box_evaluator(tape_);
  std::vector<Bound> out(tape_.output_count());
  std::vector<Choice> choices(tape_.code.size());
  size_t decided = 0;
  for (uint32_t b = 0; b < 300; ++b) {
    // Boxes from a cell's width to the whole range, around the ops' inputs.
    const float w = std::ldexp(1.0f, -int(b % 12)) * 9;
    auto at = [&](uint32_t k) { return -9 + 18 * unit_float(hash32(43, b, k)); };
    const Interval ix(at(0), at(0) + w), iy(at(1), at(1) + w), iz(at(2), at(2) + w);
    std::fill(choices.begin(), choices.end(), Choice::Keep);
    bounds->eval(ix, iy, iz, out.data(), choices.data());
    for (const Choice c : choices) decided += c != Choice::Keep;
    const Tape pruned = prune(tape_, choices);
    BatchEvaluator short_tape(pruned);
    // Points in the box: its corners and random ones.
    x_.clear(), y_.clear(), z_.clear();
    for (int c = 0; c < 8; ++c) add(Vec3(c & 1 ? ix.hi : ix.lo, c & 2 ? iy.hi : iy.lo, c & 4 ? iz.hi : iz.lo));
    for (uint32_t i = 0; i < 64; ++i)
      add(Vec3(ix.lo + w * unit_float(hash32(44, b, 3 * i)), iy.lo + w * unit_float(hash32(44, b, 3 * i + 1)),
               iz.lo + w * unit_float(hash32(44, b, 3 * i + 2))));
    for (float& v : x_) v = std::min(v, ix.hi);  // rounding may step past the top
    for (float& v : y_) v = std::min(v, iy.hi);
    for (float& v : z_) v = std::min(v, iz.hi);
    const size_t n = x_.size();
    const std::vector<float> want = run(full, tape_, 0, n), got = run(short_tape, pruned, 0, n);
    for (size_t i = 0; i < want.size(); ++i)
      ASSERT_EQ(std::memcmp(&want[i], &got[i], 4), 0)
          << op_name(i / n) << " at (" << x_[i % n] << ", " << y_[i % n] << ", " << z_[i % n] << ") in box " << b
          << ": pruned " << got[i] << ", full " << want[i];
  }
  EXPECT_GT(decided, 1000u);  // the boxes decide many of min, max, select, abs, sign, mask
}

TEST(Conformance, IntervalBoundsAreTightEnoughToCull) {
  {
    // Perlin over a box a tenth of a cell wide is bounded to within a few tenths.
    const Tape prog = compile({perlin(0)});
    IntervalEvaluator iv(prog);
    Bound b;
    iv.eval(Interval(0.31f, 0.41f), Interval(1.52f, 1.62f), Interval(-0.73f, -0.63f), &b);
    EXPECT_LT(b.v.hi - b.v.lo, 0.5f);
  }
  // A sphere's level set is negative far from it, and its cache says so too.
  const Field ball = Field(0.5f) - length(identity());
  const Tape prog = compile({ball});
  IntervalEvaluator iv(prog);
  Bound b;
  iv.eval(Interval(0.8f, 0.9f), Interval(-0.05f, 0.05f), Interval(-0.05f, 0.05f), &b);
  EXPECT_LT(b.v.hi, 0.0f);
  EXPECT_FALSE(b.nan);
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.05f, 0.05f, 0.05f});
  const Tape cached = compile({max(grid_field(sample_to_grid(ball, d, -1.0f)), Field(0.0f))});
  IntervalEvaluator ic(cached);
  ic.eval(Interval(0.75f, 0.95f), Interval(0.6f, 0.8f), Interval(-0.1f, 0.1f), &b);
  EXPECT_EQ(b.v.hi, 0.0f);  // max(negative values, 0): exactly empty
  ic.eval(Interval(-0.1f, 0.1f), Interval(-0.1f, 0.1f), Interval(-0.1f, 0.1f), &b);
  EXPECT_GT(b.v.lo, 0.15f);  // inside: bounded away from 0 (bricks of 8 cells widen it from 0.33)
  ic.eval(Interval(2, 3), Interval(2, 3), Interval(2, 3), &b);
  EXPECT_EQ(b.v.hi, 0.0f);  // outside the domain: the background, clamped
}

}  // namespace
}  // namespace felt
