// Exact derivatives: symbolic gradients and Hessians against finite differences.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "field/field.h"
#include "grid/cache.h"
#include "noise/noise_fields.h"
#include "test_util.h"

namespace felt {
namespace {

using test::Probe;

struct Case {
  std::string name;
  std::function<Field()> build;
  float h = 1e-2f;  // finite-difference step
};

Field x() { return identity(); }
Field x0() { return component(identity(), 0); }
Field x1() { return component(identity(), 1); }
Field x2() { return component(identity(), 2); }
Field warp() { return make_vector(x1() * x2(), x0() + x2(), x0() * x1() + Field(0.5f)); }

std::vector<Case> scalar_cases() {
  return {
      {"inner_product", [] { return x() * x(); }},
      {"radius", [] { return sqrt(x() * x()); }},
      {"trig_exp", [] { return sin(x0()) * exp(-(x1() * x1())) + cos(x2()); }},
      {"pow_constant_exponent", [] { return pow(x() * x() + Field(1.0f), Field(0.75f)); }},
      {"pow_field_exponent", [] { return pow(Field(2.0f) + x0() * x0(), x1()); }},
      {"log", [] { return log(Field(1.0f) + x() * x()); }},
      {"quotient", [] { return x0() / (Field(2.0f) + x1() * x1()); }},
      {"compose_chain_rule", [] { return compose(sin(x0()) * x1() + x2() * x2(), warp()); }},
      {"compose_twice", [] { return compose(compose(x0() * x1() * x2(), warp()), Field(0.5f) * warp()); }},
      {"det_of_jacobian", [] { return det(grad(warp()) + Field(Mat3::identity())); }},
      {"inverse",
       [] {
         const Field m = grad(warp()) + Field(Mat3::identity()) * Field(3.0f);
         return x() * (inverse(m) * x());
       }},
      {"cross_dot", [] { return dot(cross(x(), Field(Vec3(1, 2, 3))), x() + Field(Vec3(0.5f, -1, 2))); }},
      {"normalize", [] { return normalize(x() + Field(Vec3(3, 0, 0))) * Field(Vec3(1, 2, -1)); }},
      {"quadratic_form", [] { return warp() * (grad(warp()) * warp()); }},
      {"min_max_clamp",
       [] { return min(x0(), x1()) + max(x1() * x2(), x0()) + clamp(x2(), Field(-0.3f), Field(0.4f)); }},
      {"abs_select", [] { return abs(x0() - x1()) + select(x2(), x0() * x0(), x1()); }},
      {"advect", [] { return advect(x() * x(), warp(), Field(0.1f)); }},
      {"perlin", [] { return perlin(); }, 2e-3f},
      {"fractal_sum", [] { return fractal_sum(perlin(3), 3.5f, 1.3f, 2.0f, 0.5f); }, 2e-3f},
      {"pyroclastic_sphere",
       [] {
         return Field(1.0f) - length(x()) + abs(compose(fractal_sum(perlin(), 4, 1.0f, 2.0f, 0.5f), normalize(x())));
       },
       2e-3f},
      {"worley", [] { return worley(5); }, 2e-3f},
      {"noise_composed", [] { return compose(perlin(1), warp()) * x0(); }, 2e-3f},
  };
}

std::vector<Case> vector_cases() {
  return {
      {"warp", [] { return warp(); }},
      {"noisy_velocity",
       [] {
         return noisy_velocity(perlin(), {0.3f, 0.1f, 0.7f}, {1.3f, 2.1f, 0.2f});
       },
       2e-3f},
      {"matvec", [] { return grad(warp()) * x(); }},
      {"vecmat", [] { return x() * grad(warp()); }},
      {"cross", [] { return cross(x(), warp()); }},
      {"scaled", [] { return sin(x0()) * warp(); }},
      {"compose_vector", [] { return compose(warp(), Field(2.0f) * warp()); }},
      {"curl", [] { return curl(warp()); }},
  };
}

// Asserts grad agrees with finite differences wherever the function is smooth at the
// scale of the stencil (FD with h and h/2 agree), which skips the rare kink of abs,
// min, Worley cells and the like.
void check_gradient(const Case& c, FieldType expect_type) {
  const Field f = c.build();
  ASSERT_EQ(f.type(), expect_type);
  Probe value(f), gradient(grad(f));
  int checked = 0;
  for (const Vec3& p : test::random_points(60, -1.2f, 1.2f, 17)) {
    const FieldValue g = gradient(p);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < component_count(f.type()); ++j) {
        if (!test::smooth_at(value, p, i, j, c.h)) continue;
        const float d2 = test::fd(value, p, i, j, c.h / 2);
        ++checked;
        // grad(s)[i] = ds/dx_i; grad(v)[i][j] = dv_j/dx_i
        const float exact = g.v[size_t(f.type() == FieldType::Scalar ? i : 3 * i + j)];
        EXPECT_TRUE(test::near_rel(exact, d2, 2e-3f, 2e-3f))
            << c.name << " d/dx" << i << " component " << j << " at (" << p.x << ", " << p.y << ", " << p.z << ")";
      }
    }
  }
  EXPECT_GT(checked, 100) << c.name;
}

TEST(Derivative, ScalarGradientsMatchFiniteDifferences) {
  for (const Case& c : scalar_cases()) check_gradient(c, FieldType::Scalar);
}

TEST(Derivative, VectorGradientsMatchFiniteDifferences) {
  for (const Case& c : vector_cases()) check_gradient(c, FieldType::Vector);
}

TEST(Derivative, HessiansMatchFiniteDifferencesOfGradientsAndAreSymmetric) {
  for (const Case& c : scalar_cases()) {
    if (c.name == "worley") continue;  // Hessian of a distance is singular at features
    const Field f = c.build();
    Probe g(grad(f)), h(grad(grad(f)));
    for (const Vec3& p : test::random_points(20, -1.2f, 1.2f, 23)) {
      const Mat3 hm = h.m(p);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          if (!test::smooth_at(g, p, i, j, c.h)) continue;
          const float d2 = test::fd(g, p, i, j, c.h / 2);
          EXPECT_TRUE(test::near_rel(hm.m[i][j], d2, 3e-3f, 3e-3f)) << c.name << " H" << i << j;
          EXPECT_TRUE(test::near_rel(hm.m[i][j], hm.m[j][i], 1e-4f, 1e-4f)) << c.name;
        }
    }
  }
}

TEST(Derivative, GradOfIdentityIsIdentityMatrix) {
  const Field g = grad(identity());
  ASSERT_TRUE(g.node()->is_constant());
  const Mat3 m = evaluate(g, {0.3f, 5, -2}).matrix();
  EXPECT_EQ(m, Mat3::identity());
}

TEST(Derivative, GridlessAdvectionGradientIdentityEq7_7) {
  // grad(rho_{n+1}) = (1 - dt grad u) . grad(rho_n)(X),  X = x - dt u
  const Field rho = fractal_sum(perlin(), 2, 1.0f, 2.0f, 0.5f) + x() * x();
  const Field u = noisy_velocity(perlin(9), {0.1f, 0.2f, 0.3f}, {0.7f, 0.1f, 0.4f});
  const Field dt(0.05f);
  const Field next = advect(rho, u, dt);
  const Field lhs = grad(next);
  const Field rhs = (Field(Mat3::identity()) - dt * grad(u)) * compose(grad(rho), identity() - dt * u);
  Probe l(lhs), r(rhs);
  for (const Vec3& p : test::random_points(50, -2, 2, 5)) {
    const Vec3 a = l.v(p), b = r.v(p);
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(test::near_rel(a[i], b[i], 1e-5f, 1e-6f));
  }
}

TEST(Derivative, AdvectChainGradientMatchesFiniteDifferences) {
  const Field u = noisy_velocity(perlin(2), {0.1f, 0.2f, 0.3f}, {0.7f, 0.1f, 0.4f});
  Field rho = sin(x0() * Field(2.0f)) * cos(x1()) + x2();
  for (int i = 0; i < 20; ++i) rho = advect(rho, u, Field(0.03f));
  check_gradient({"advect_chain", [&] { return rho; }, 4e-3f}, FieldType::Scalar);
}

TEST(Derivative, IdentitiesOfVectorCalculus) {
  const Field s = sin(x0()) * x1() * x1() + exp(x2() * x0());
  const Field v = warp() * sin(x2());
  Probe curl_grad(curl(grad(s))), div_curl(div(curl(v))), div_x(div(identity()));
  for (const Vec3& p : test::random_points(30, -1, 1, 3)) {
    const Vec3 c = curl_grad.v(p);
    EXPECT_NEAR(c.x, 0, 1e-5f);
    EXPECT_NEAR(c.y, 0, 1e-5f);
    EXPECT_NEAR(c.z, 0, 1e-5f);
    EXPECT_NEAR(div_curl.s(p), 0, 1e-5f);
    EXPECT_EQ(div_x.s(p), 3.0f);
  }
}

TEST(Derivative, CacheOfLinearFunctionHasExactGradient) {
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0.2f, 0.4f, -0.3f}, {0.25f, 0.25f, 0.25f});
  const Vec3 a(0.5f, -2, 1.5f);
  const Field lin = x() * Field(a) + Field(3.0f);
  const Field c = grid_field(sample_to_grid(lin, d));
  Probe g(grad(c));
  // Inside the hull of cell centres, away from the boundary half-cell.
  for (const Vec3& u : test::random_points(100, 0.2f, 0.8f, 8)) {
    const Vec3 p = d.to_world(hadamard(u, d.lengths()));
    const Vec3 v = g.v(p);
    EXPECT_NEAR(v.x, a.x, 2e-5f);
    EXPECT_NEAR(v.y, a.y, 2e-5f);
    EXPECT_NEAR(v.z, a.z, 2e-5f);
  }
  // Chain rule through a sampled cache: grad(c(X)) = grad(X) * cachegrad(c, X).
  const Field w = Field(0.3f) * warp() + Field(d.to_world(d.lengths() * 0.5f));
  Probe composed(grad(compose(c, w)));
  Probe jacobian(grad(w));
  int checked = 0;
  for (const Vec3& p : test::random_points(30, -0.6f, 0.6f, 4)) {
    // Only where X(p) lies between cell centres, not in the boundary half-cell.
    const Vec3 l = d.to_local(evaluate(w, p).vector());
    bool interior = true;
    for (int a2 = 0; a2 < 3; ++a2) interior &= l[a2] > d.cell_size()[a2] && l[a2] < d.lengths()[a2] - d.cell_size()[a2];
    if (!interior) continue;
    ++checked;
    const Vec3 got = composed.v(p), want = jacobian.m(p) * a;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], 2e-5f);
  }
  EXPECT_GT(checked, 10);
}

TEST(Derivative, CacheHessianIsCentralDifferenceOfInterpolantGradient) {
  // A quadratic sampled on a fine grid: its Hessian comes out close to the exact one.
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.02f, 0.02f, 0.02f});
  const Field q = x0() * x0() + Field(2.0f) * x0() * x1() + Field(0.5f) * x2() * x2();
  const Field c = grid_field(sample_to_grid(q, d), Interpolation::Cubic);
  Probe h(grad(grad(c)));
  for (const Vec3& p : test::random_points(20, -0.5f, 0.5f, 6)) {
    const Mat3 m = h.m(p);
    EXPECT_NEAR(m.m[0][0], 2, 2e-2f);
    EXPECT_NEAR(m.m[0][1], 2, 2e-2f);
    EXPECT_NEAR(m.m[1][0], 2, 2e-2f);
    EXPECT_NEAR(m.m[2][2], 1, 2e-2f);
    EXPECT_NEAR(m.m[1][1], 0, 2e-2f);
  }
}

}  // namespace
}  // namespace felt
