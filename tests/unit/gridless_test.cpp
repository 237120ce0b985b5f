// Gridless advection chains (ch. 6.2, 7): linear build size, each step evaluated once
// per point, cost proportional to the number of steps.
#include <gtest/gtest.h>

#include "field/eval_batch.h"
#include "grid/cache.h"
#include "grid/sampler.h"
#include "noise/noise_fields.h"
#include "test_util.h"

namespace felt {
namespace {

struct Chain {
  std::vector<GridRef> velocities;  // one per step, cycling through a few caches
  Field density;
  size_t nodes_built = 0;
};

std::vector<GridRef> velocity_caches(int count) {
  const Domain d({-2, -2, -2}, {4, 4, 4}, {0, 0, 0}, {0.125f, 0.125f, 0.125f});
  std::vector<GridRef> caches;
  for (int i = 0; i < count; ++i)
    caches.push_back(sample_to_grid(noisy_velocity(perlin(uint32_t(i)), {0.3f, 0.1f, 0.7f}, {1.1f, 0.4f, 0.2f}), d));
  return caches;
}

Chain build_chain(int steps, const std::vector<GridRef>& caches, float dt) {
  Chain c;
  const Field rho0 = Field(1.0f) - length(identity());
  const size_t before = Node::live_count();
  Field rho = rho0;
  for (int i = 0; i < steps; ++i) {
    const GridRef& g = caches[size_t(i) % caches.size()];
    c.velocities.push_back(g);
    rho = advect(rho, grid_field(g), Field(dt));
  }
  c.nodes_built = Node::live_count() - before;
  c.density = rho;
  return c;
}

int count_samples(const Tape& p) {
  int n = 0;
  for (const Instr& i : p.code) n += i.op == TapeOp::Leaf;
  return n;
}

TEST(Gridless, ThousandStepChainIsLinearInSizeAndWork) {
  const auto caches = velocity_caches(4);
  const Chain c100 = build_chain(100, caches, 0.01f);
  const Chain c1000 = build_chain(1000, caches, 0.011f);  // shares no nodes with c100
  // Memory: one compose node per step, plus identity() - dt*u once per velocity cache
  // (hash-consing shares it between the steps that reuse a cache).
  EXPECT_GE(c1000.nodes_built, 1000u);
  EXPECT_LE(c1000.nodes_built, 1000u + 3 * caches.size() + 2);
  // Work: each step's velocity is sampled exactly once per point ...
  const Tape p100 = compile({c100.density}), p1000 = compile({c1000.density});
  EXPECT_EQ(count_samples(p100), 100);
  EXPECT_EQ(count_samples(p1000), 1000);
  // ... and the whole program grows by the same factor (cost ratio ~ 10).
  EXPECT_NEAR(double(p1000.code.size()) / double(p100.code.size()), 10.0, 0.3);
}

TEST(Gridless, ChainEqualsStepByStepBacktrace) {
  // rho_n(x) = rho_0(X_1(X_2(...X_n(x)))) with X_i(p) = p - dt u_i(p): trace back by hand.
  const auto caches = velocity_caches(3);
  const float dt = 0.02f;
  const Chain c = build_chain(250, caches, dt);
  test::Probe probe(c.density);
  for (const Vec3& x : test::random_points(40, -1.2f, 1.2f, 21)) {
    float p[3] = {x.x, x.y, x.z};
    for (size_t i = c.velocities.size(); i-- > 0;) {
      float u[3];
      float* outs[3] = {&u[0], &u[1], &u[2]};
      sample_grid(*c.velocities[i], Interpolation::Linear, 0, &p[0], &p[1], &p[2], 1, outs);
      for (int a = 0; a < 3; ++a) p[a] = p[a] - dt * u[a];
    }
    const float want = 1.0f - std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    EXPECT_NEAR(probe.s(x), want, 1e-6f);
  }
}

TEST(Gridless, SelmaMapEqualsGridlessDensity) {
  // ch. 8: density = advect(density, u, dt) equals compose(initial, Xmap) with
  // Xmap = advect(Xmap, u, dt), Xmap0 = identity().
  const auto caches = velocity_caches(2);
  const Field rho0 = fractal_sum(perlin(), 2, 1.0f, 2.0f, 0.5f) + Field(0.5f) - length(identity());
  Field rho = rho0, xmap = identity();
  for (int i = 0; i < 30; ++i) {
    const Field u = grid_field(caches[size_t(i) % 2]);
    rho = advect(rho, u, Field(0.03f));
    xmap = advect(xmap, u, Field(0.03f));
  }
  test::Probe a(rho), b(compose(rho0, xmap));
  for (const Vec3& x : test::random_points(50, -1, 1, 22)) EXPECT_EQ(a.s(x), b.s(x));
}

}  // namespace
}  // namespace felt
