// Exact gradients of the level-set primitives (box, cone, torus, plane, sphere) and their
// unions are finite everywhere and match finite differences wherever the field is smooth
// at the stencil's scale, inside and outside: the derivatives of sqrt, length, abs, min
// and max never invent NaN at their kinks (docs/engine.md#derivatives).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lang/builtins.h"
#include "test_util.h"

namespace felt {
namespace {

using test::Probe;

// A level set made by the language's own builtin, as a script would make it.
Field builtin(const std::string& name, std::vector<lang::Value> args) {
  const lang::Builtin* b = lang::builtins().find(name);
  EXPECT_NE(b, nullptr) << name;
  lang::CallArgs call;
  call.params = &b->overloads.at(0).params;
  call.values = std::move(args);
  return b->overloads.at(0).impl(call).as_field();
}

Field box() { return builtin("box", {Vec3(0.1f, 0, 0), Vec3(1.2f, 0.8f, 1.0f)}); }
Field cone() { return builtin("cone", {Vec3(0, 0.9f, 0.1f), Vec3(0, -1, 0), 0.5, 1.1}); }
Field torus() { return builtin("torus", {Vec3(-0.2f, 0, 0.3f), Vec3(0, 0, 1), 0.7, 0.2}); }
Field plane() { return builtin("plane", {Vec3(0, -0.6f, 0), Vec3(0, 1, 0.2f)}); }
Field sphere() { return builtin("sphere", {Vec3(0.3f, 0.2f, 0), 0.5}); }

struct Shape {
  const char* name;
  Field f;
};

std::vector<Shape> shapes() {
  return {{"box", box()},
          {"cone", cone()},
          {"torus", torus()},
          {"plane", plane()},
          {"sphere", sphere()},
          // Positive inside: a union is the max, an intersection the min.
          {"union", max(max(box(), cone()), max(torus(), plane()))},
          {"intersection", min(box(), max(sphere(), torus()))},
          {"carved", min(box(), -sphere())}};
}

// Second-order central difference in double from float evaluations.
float central(Probe& p, const Vec3& x, int axis, float h) {
  Vec3 a = x, b = x;
  a[axis] += h;
  b[axis] -= h;
  return float((double(p.s(a)) - double(p.s(b))) / (2.0 * double(h)));
}

TEST(SdfGradient, FiniteEverywhereAndEqualToCentralDifferences) {
  const float h = 1e-3f;
  for (const Shape& s : shapes()) {
    Probe f(s.f), g(grad(s.f));
    int compared = 0, inside = 0, outside = 0;
    std::vector<Vec3> pts = test::random_points(400, -1.6f, 1.6f, 7);
    for (const Vec3& p : test::random_points(400, -0.7f, 0.7f, 8)) pts.push_back(p);  // near the shapes
    for (const Vec3& p : pts) {
      const Vec3 exact = g.v(p);
      for (int axis = 0; axis < 3; ++axis) {
        ASSERT_TRUE(std::isfinite(exact[axis])) << s.name << " at (" << p.x << ", " << p.y << ", " << p.z << ")";
        // Skip points whose stencil straddles a kink: steps h and h/4 then disagree.
        const float a = central(f, p, axis, h), b = central(f, p, axis, h / 4);
        if (std::fabs(a - b) > 1e-3f) continue;
        EXPECT_NEAR(exact[axis], a, 1e-3f)
            << s.name << " axis " << axis << " at (" << p.x << ", " << p.y << ", " << p.z << ")";
        ++compared;
      }
      (f.s(p) > 0 ? inside : outside)++;
    }
    // The check is not vacuous: nearly every point is compared, on both sides.
    EXPECT_GT(compared, int(0.95 * 3 * pts.size())) << s.name;
    EXPECT_GT(inside, 20) << s.name;
    EXPECT_GT(outside, 20) << s.name;
  }
}

// The points where a primitive's formula has its kinks: centres, axes, apex, faces.
TEST(SdfGradient, FiniteAtTheKinks) {
  const std::vector<std::pair<Field, Vec3>> cases = {
      {box(), Vec3(0.1f, 0, 0)},        // centre: every |q| term ties
      {box(), Vec3(0.7f, 0.4f, 0.5f)},  // a corner
      {box(), Vec3(0.1f, 0.4f, 0)},     // a face
      {sphere(), Vec3(0.3f, 0.2f, 0)},  // centre: length(0)
      {torus(), Vec3(-0.2f, 0, 0.3f)},  // centre, on the axis
      {torus(), Vec3(-0.2f, 0, 1.0f)},  // the axis, off centre
      {cone(), Vec3(0, 0.9f, 0.1f)},    // apex
      {cone(), Vec3(0, 0.5f, 0.1f)},    // the axis
  };
  for (const auto& [f, p] : cases) {
    const Vec3 gv = Probe(grad(f)).v(p);
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(gv[i])) << "at (" << p.x << ", " << p.y << ", " << p.z << ")";
  }
  // Inside a box the gradient is the nearest face's normal: exactly (0, 1, 0) near y's face.
  const Vec3 gb = Probe(grad(box())).v(Vec3(0.1f, 0.35f, 0.02f));
  EXPECT_EQ(gb, Vec3(0, -1, 0));
}

// Hessians stay finite too (the derivative of the guard is itself guarded).
TEST(SdfGradient, HessianOfABoxIsFinite) {
  Probe hess(grad(grad(box())));
  for (const Vec3& p : test::random_points(200, -1.2f, 1.2f, 3)) {
    const Mat3 m = hess.m(p);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_TRUE(std::isfinite(m.m[i][j])) << i << j;
  }
}

// pow with an exponent below 1 at a zero base, and min/max with a NaN operand: the
// derivative takes the branch the value takes, never 0 * inf.
TEST(SdfGradient, PowAtZeroAndMinMaxWithNaN) {
  const Field x0 = component(identity(), 0), x1 = component(identity(), 1);
  const Field flat = max(x0, Field(0.0f));  // exactly 0 for x < 0, so pow(flat, 0.5) has 0 * inf
  const Vec3 gp = Probe(grad(pow(flat, Field(0.5f)))).v(Vec3(-0.5f, 0, 0));
  EXPECT_EQ(gp, Vec3(0, 0, 0));
  const Field nan_below = sqrt(x1);  // NaN for y < 0
  const Vec3 gmin = Probe(grad(min(x0, nan_below))).v(Vec3(0.3f, -1, 0));
  EXPECT_EQ(gmin, Vec3(1, 0, 0));  // min(a, NaN) = a, so its gradient is grad a
  const Vec3 gmax = Probe(grad(max(x0, nan_below))).v(Vec3(0.3f, -1, 0));
  EXPECT_EQ(gmax, Vec3(1, 0, 0));
}

}  // namespace
}  // namespace felt
