// grid/: sparse caches — brick plans from interval bounds, reads equal to dense ones to
// the bit, clamps, the storage rule, memory, cubic bounds (.vdb
// without densifying: vdb_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "field/eval_interval.h"
#include "grid/cache.h"
#include "grid/grid_bounds.h"
#include "grid/sampler.h"
#include "grid/vdb_io.h"
#include "noise/noise_fields.h"
#include "sparse_test_util.h"
#include "test_util.h"
#include "util/error.h"
#include "util/memory_limit.h"
#include "util/parallel.h"

namespace felt {
namespace {

using test::expect_same_cells;
using test::expect_same_reads;
using test::kDomain;
using test::options;
using test::same_bits;
using test::sphere;

TEST(SparseCache, ClampedLevelSetStoresOnlyItsBandAndReadsLikeDense) {
  const GridOptions sparse = options(Storage::Sparse, -0.06f, 0.06f), dense = options(Storage::Dense, -0.06f, 0.06f);
  const GridRef s = sample_to_grid(sphere(0.5f), kDomain, -0.06f, Outside::Background, sparse);
  const GridRef d = sample_to_grid(sphere(0.5f), kDomain, -0.06f, Outside::Background, dense);
  ASSERT_TRUE(s->sparse());
  ASSERT_FALSE(d->sparse());
  expect_same_cells(*s, *d);
  expect_same_reads(s, d);
  // The band is a shell 0.12 thick around a sphere of radius 0.5: about 0.38 of the
  // domain's volume... of bricks 0.16 wide it meets fewer than a third.
  const SparseBricks& b = s->sparse_bricks();
  EXPECT_LT(double(b.stored()), 0.35 * double(b.table.size()));
  EXPECT_GT(double(b.stored()), 0.05 * double(b.table.size()));
  EXPECT_EQ(b.constant_blocks, 2u);  // -0.06 outside, 0.06 inside
  EXPECT_LT(s->storage_bytes(), 0.4 * d->storage_bytes());
  // Every cell holds the clamped distance, computed on its own.
  test::Probe f(sphere(0.5f));
  for (int64_t k = 0; k < s->nz(); k += 7)
    for (int64_t j = 0; j < s->ny(); j += 5)
      for (int64_t i = 0; i < s->nx(); i += 3)
        ASSERT_TRUE(same_bits(s->at(i, j, k), std::clamp(f.s(kDomain.cell_center(i, j, k)), -0.06f, 0.06f)));
}

TEST(SparseCache, EveryOutsideAndVectorGridsReadLikeDense) {
  // A field the bounds cannot decide anywhere, forced sparse: every brick stored, and
  // every read path (periodic wrap, extrapolation, vector gradients) through the table.
  const Field noise = fractal_sum(perlin(3), 2, 2, 2, 0.5f);
  for (const Outside outside : {Outside::Background, Outside::Periodic, Outside::Extrapolate}) {
    const Domain d({-0.7f, -0.6f, -0.5f}, {1.3f, 1.1f, 0.9f}, {0.1f, 0.2f, 0}, {0.05f, 0.05f, 0.05f});
    const GridRef s = sample_to_grid(noise, d, 0.25f, outside, options(Storage::Sparse));
    const GridRef g = sample_to_grid(noise, d, 0.25f, outside, options(Storage::Dense));
    ASSERT_TRUE(s->sparse());
    expect_same_cells(*s, *g);
    expect_same_reads(s, g);
    const Field v = noisy_velocity(perlin(5), {0.1f, 0, 0}, {0, 0.2f, 0});
    const GridRef sv = sample_to_grid(v, d, Vec3(0.5f, 0, -1), outside, options(Storage::Sparse));
    const GridRef gv = sample_to_grid(v, d, Vec3(0.5f, 0, -1), outside, options(Storage::Dense));
    expect_same_cells(*sv, *gv);
    expect_same_reads(sv, gv);
  }
}

TEST(SparseCache, BricksTheBoundsDecideAreNotEvaluated) {
  // max(0, 1 - 2|x - c|): exactly 0 beyond radius 0.5, so no clamp is needed; its
  // bricks there hold 0 unevaluated. A field that would be NaN where it is evaluated
  // proves it: 0/0 only inside.
  const Field bump = max(Field(0.0f), sphere(0.5f) * Field(2.0f));
  const GridRef g = sample_to_grid(bump, kDomain, 0.0f, Outside::Background, options(Storage::Auto));
  ASSERT_TRUE(g->sparse()) << g->describe_storage();
  const SparseBricks& b = g->sparse_bricks();
  EXPECT_EQ(b.constant_blocks, 1u);
  // The ball has a sixteenth of the volume; with its bricks' margin, under a quarter.
  EXPECT_LT(double(b.stored()), 0.25 * double(b.table.size()));
  // Cost follows the occupied volume: the planner evaluated only the stored bricks, so
  // a field whose undecided bricks are few writes that many.
  const BrickPlan plan = plan_bricks(compile({bump}), kDomain, 1, {});
  EXPECT_EQ(size_t(plan.evaluated), b.stored());
  for (int64_t q = 0; q < plan.bricks(); ++q) {
    if (!plan.evaluate[size_t(q)]) { ASSERT_EQ(plan.constant[size_t(q)], 0.0f); }
  }
}

TEST(SparseCache, AutomaticStorageFollowsTheRule) {
  const Field noise = perlin(2);
  EXPECT_FALSE(sample_to_grid(noise, kDomain, 0.0f)->sparse());  // every brick needs values: dense
  EXPECT_TRUE(sample_to_grid(sphere(0.3f), kDomain, -0.05f, Outside::Background, options(Storage::Auto, -0.05f, 0.05f))
                  ->sparse());
  EXPECT_FALSE(
      sample_to_grid(sphere(0.3f), kDomain, -0.05f, Outside::Background, options(Storage::Dense, -0.05f, 0.05f))
          ->sparse());
  EXPECT_TRUE(sample_to_grid(noise, kDomain, 0.0f, Outside::Background, options(Storage::Sparse))->sparse());
  // The rule itself: a quarter, half beyond 1 GiB, or whatever does not fit dense.
  const Domain small({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {1.0f / 64, 1.0f / 64, 1.0f / 64});  // 512 bricks
  EXPECT_TRUE(stores_sparse(Storage::Auto, 128, small, 1));
  EXPECT_FALSE(stores_sparse(Storage::Auto, 129, small, 1));
  const Domain big({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {1.0f / 1024, 1.0f / 1024, 1.0f / 1024});  // 4 GiB dense
  EXPECT_TRUE(stores_sparse(Storage::Auto, 2097152 / 2, big, 1));
  EXPECT_FALSE(stores_sparse(Storage::Auto, 2097152 / 2 + 1, big, 1));
  set_memory_limit_bytes(uint64_t(1) << 30);
  EXPECT_TRUE(stores_sparse(Storage::Auto, 2097152, big, 1));  // dense cannot fit
  set_memory_limit_bytes(0);
}

TEST(SparseCache, TheSameBitsOnAnyThreadCount) {
  const Field f = sphere(0.4f) + Field(0.05f) * perlin(4);
  std::vector<GridRef> grids;
  for (const int threads : {1, 2, 3}) {
    set_thread_count(threads);
    grids.push_back(sample_to_grid(f, kDomain, -0.1f, Outside::Background, options(Storage::Sparse, -0.1f, 0.1f)));
  }
  set_thread_count(0);
  for (const GridRef& g : grids) {
    EXPECT_EQ(g->sparse_bricks().table, grids[0]->sparse_bricks().table);
    expect_same_cells(*g, *grids[0]);
  }
}

TEST(SparseCache, HugeDomainsAreSparseAndTheMemoryCheckStays) {
  // 2000^3 cells (32 GB dense): a cache over them is a brick table; a small sphere's band
  // in it is a few hundred bricks.
  const Domain huge({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.001f, 0.001f, 0.001f});
  Cache c(huge, FieldType::Scalar, -0.002f, Outside::Background, options(Storage::Auto, -0.002f, 0.002f));
  EXPECT_TRUE(c.grid()->sparse());
  c.write(Field(0.05f) - length(identity()));
  ASSERT_TRUE(c.grid()->sparse());
  EXPECT_LT(c.grid()->storage_bytes(), 1.0e8);
  test::Probe read(c.read());
  EXPECT_NEAR(read.s({0.05f, 0, 0}), 0.0f, 2e-5f);
  EXPECT_EQ(read.s({0.5f, 0, 0}), -0.002f);
  EXPECT_EQ(read.s({0, 0, 0}), 0.002f);
  // The memory check comes before the pool: a tight limit refuses a larger sphere's
  // band (about 150 000 bricks, 300 MB), naming the bricks.
  set_memory_limit_bytes(uint64_t(250) << 20);
  try {
    c.write(Field(0.7f) - length(identity()));
    ADD_FAILURE() << "wrote past the memory limit";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("sparse scalarcache"), std::string::npos) << m;
    EXPECT_NE(m.find("bricks stored"), std::string::npos) << m;
    EXPECT_NE(m.find("memory limit"), std::string::npos) << m;
  }
  set_memory_limit_bytes(0);
  EXPECT_NEAR(test::Probe(c.read()).s({0.05f, 0, 0}), 0.0f, 2e-5f);  // the failed write lost nothing
  // A dense cache of it is refused at the declaration, as before; so is a brick table
  // beyond memory.
  EXPECT_THROW(Cache(huge, FieldType::Scalar, 0.0f, Outside::Background, options(Storage::Dense)), Error);
  const Domain absurd({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {1e-5f, 1e-5f, 1e-5f});
  EXPECT_THROW(Cache(absurd, FieldType::Scalar), Error);
}

TEST(SparseCache, CubicBoundsHoldAndAreTight) {
  // Bernstein hulls of the Catmull-Rom patches: every cubic sample inside a box lies in
  // its bound, and the bound of the whole grid is within a few percent of the samples'
  // range (the cells' range widened by the kernel's overshoot was 1.95 times it).
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {1.0f / 40, 1.0f / 40, 1.0f / 40});
  for (const Outside outside : {Outside::Background, Outside::Periodic}) {
    const GridRef g = sample_to_grid(fractal_sum(perlin(6), 2, 4, 2, 0.5f), d, 0.0f, outside);
    const Field f = grid_field(g, Interpolation::Cubic);
    test::Probe probe(f);
    float lo = INFINITY, hi = -INFINITY;
    for (const Vec3& p : test::random_points(20000, 0.01f, 0.99f, 3)) {
      const float v = probe.s(p);
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    float clo = INFINITY, chi = -INFINITY;  // the cells' range
    for (int64_t k = 0; k < g->nz(); ++k)
      for (int64_t j = 0; j < g->ny(); ++j)
        for (int64_t i = 0; i < g->nx(); ++i) clo = std::min(clo, g->at(i, j, k)), chi = std::max(chi, g->at(i, j, k));
    bool nan = false;
    const Interval whole = grid_value_bounds(*g, Interpolation::Cubic, 0, Interval(0.0f, 1.0f), Interval(0.0f, 1.0f),
                                             Interval(0.0f, 1.0f), nan);
    EXPECT_LE(whole.lo, std::min(lo, clo));
    EXPECT_GE(whole.hi, std::max(hi, chi));
    EXPECT_LT(whole.hi - whole.lo, 1.3f * (chi - clo));  // the overshoot rule gives 1.95x
    for (const Vec3& c : test::random_points(200, 0.0f, 0.9f, 8)) {
      const Interval box[3] = {Interval(c.x, c.x + 0.1f), Interval(c.y, c.y + 0.07f), Interval(c.z, c.z + 0.05f)};
      const Interval b = grid_value_bounds(*g, Interpolation::Cubic, 0, box[0], box[1], box[2], nan);
      for (const Vec3& u : test::random_points(50, 0, 1, 9)) {
        const float v = probe.s({box[0].lo + u.x * 0.1f, box[1].lo + u.y * 0.07f, box[2].lo + u.z * 0.05f});
        ASSERT_GE(v, b.lo);
        ASSERT_LE(v, b.hi);
      }
    }
  }
}

}  // namespace
}  // namespace felt
