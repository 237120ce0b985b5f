// grid/: cachewrite and cacheread, interpolation, background, rotation, limits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "field/eval_interval.h"
#include "field/evaluate.h"
#include "grid/cache.h"
#include "grid/sampler.h"
#include "noise/noise_fields.h"
#include "test_util.h"
#include "util/error.h"
#include "util/memory_limit.h"
#include "util/parallel.h"

namespace felt {
namespace {

using test::Probe;

Field x0() { return component(identity(), 0); }
Field x1() { return component(identity(), 1); }
Field x2() { return component(identity(), 2); }

// A trilinear function: every monomial of degree <= 1 in each coordinate.
Field trilinear() {
  return Field(0.5f) + Field(2.0f) * x0() - x1() + Field(0.25f) * x2() + x0() * x1() - Field(1.5f) * x1() * x2() +
         Field(0.75f) * x0() * x2() + Field(2.0f) * x0() * x1() * x2();
}

TEST(Cache, TrilinearReadReproducesTrilinearFunctionExactly) {
  // Axis-aligned, so the function is trilinear in index space too.
  const Domain d({-1, -2, -0.5f}, {2, 3, 1.5f}, {0, 0, 0}, {0.125f, 0.25f, 0.125f});
  const Field c = grid_field(sample_to_grid(trilinear(), d));
  Probe got(c), want(trilinear());
  // Anywhere inside the hull of cell centres.
  for (const Vec3& u : test::random_points(500, 0, 1, 2)) {
    const Vec3 lo = d.cell_center(0, 0, 0), hi = d.cell_center(d.cells()[0] - 1, d.cells()[1] - 1, d.cells()[2] - 1);
    const Vec3 p(lo.x + u.x * (hi.x - lo.x), lo.y + u.y * (hi.y - lo.y), lo.z + u.z * (hi.z - lo.z));
    EXPECT_NEAR(got.s(p), want.s(p), 2e-5f * (1 + std::fabs(want.s(p))));
  }
}

// The eight-lane kernels (grid/sampler_avx2.cpp: trilinear values, with gradients, and
// Catmull-Rom values) against the scalar loops, point by point (a batch of one point
// takes the scalar loop): every bit, over rotated grids, the smallest grids they take,
// axes of one cell, background and periodic outsides, signed zeros in the data, and
// points inside, on the edges, outside, far away, infinite and NaN.
TEST(Cache, Avx2KernelsGiveTheScalarBitsLaneByLane) {
  const Field x = identity();
  const Field wavy = sin(Field(3.0f) * component(x, 0)) * cos(Field(2.0f) * component(x, 1)) - length(x);
  const std::vector<Domain> domains = {
      Domain({-1, -1, -1}, {2, 2, 2}, {0.3f, -0.2f, 0.5f}, {0.1f, 0.1f, 0.1f}),
      Domain({-0.9f, -1, -0.8f}, {0.8f, 1, 1.2f}, {0, 0, 0}, {0.2f, 0.2f, 0.2f}),  // 4 x 5 x 6: the kernels' least
      Domain({-1, -0.5f, -1}, {2, 0.1f, 2}, {0, 0, 0}, {0.25f, 0.1f, 0.125f}),     // one cell along y
      Domain({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {1, 1, 1})};                         // one cell
  struct Kernel {
    Interpolation interpolation;
    int order;
  };
  const Kernel kernels[] = {{Interpolation::Linear, 0}, {Interpolation::Linear, 1}, {Interpolation::Cubic, 0}};
  for (const Domain& d : domains) {
    const GridRef sampled = sample_to_grid(wavy, d, 0.25f);
    auto g = std::make_shared<GridData>(d, 1, 0.25f);
    float* v = g->mutable_data();
    std::copy(sampled->data(), sampled->data() + sampled->value_count(), v);
    for (size_t i = 0; i < g->value_count(); i += 7) v[i] = (i / 7) % 2 ? 0.0f : -0.0f;
    std::vector<float> px, py, pz;
    for (const Vec3& p : test::random_points(4000, -1.3f, 1.3f, 71))
      px.push_back(p.x), py.push_back(p.y), pz.push_back(p.z);
    // Cell centres and the edges of the cells' hull, exactly: u = -0.5 and n - 0.5.
    for (int64_t c = 0; c < d.cells()[0]; ++c) {
      for (const float e : {-0.5f, 0.0f, float(d.cells()[1]) - 0.5f}) {
        const Vec3 p = d.index_to_world(Vec3(float(c), e - 0.5f, 0.0f));
        px.push_back(p.x), py.push_back(p.y), pz.push_back(p.z);
      }
    }
    const float odd[] = {NAN, INFINITY, -INFINITY, 0.0f, -0.0f, 1e30f, -7.3e6f};
    for (const float a : odd)
      for (const float b : odd) px.push_back(a), py.push_back(b), pz.push_back(0.5f);
    while (px.size() % 8) px.push_back(0.1f), py.push_back(0.2f), pz.push_back(0.3f);
    const size_t n = px.size();
    for (const Outside outside : {Outside::Background, Outside::Periodic}) {
      g->set_outside(outside);
      for (const Kernel& k : kernels) {
        const size_t outputs = k.order ? 4 : 1;
        std::vector<float> batch(n * outputs), one(n * outputs);
        std::vector<float*> b(outputs), o(outputs);
        for (size_t c = 0; c < outputs; ++c) b[c] = batch.data() + c * n;
        sample_grid(*g, k.interpolation, k.order, px.data(), py.data(), pz.data(), n, b.data());
        for (size_t i = 0; i < n; ++i) {
          for (size_t c = 0; c < outputs; ++c) o[c] = one.data() + c * n + i;
          sample_grid(*g, k.interpolation, k.order, &px[i], &py[i], &pz[i], 1, o.data());
          for (size_t c = 0; c < outputs; ++c)
            ASSERT_EQ(std::memcmp(&batch[c * n + i], &one[c * n + i], 4), 0)
                << "output " << c << " at (" << px[i] << ", " << py[i] << ", " << pz[i] << "): " << batch[c * n + i]
                << " in a batch, " << one[c * n + i] << " alone, in " << d.describe() << ", "
                << (k.interpolation == Interpolation::Cubic ? "cubic" : "linear") << " order " << k.order
                << (outside == Outside::Periodic ? ", periodic" : "");
        }
      }
    }
  }
}

TEST(Cache, CellCentresHoldTheFieldValues) {
  const Domain d({0, 0, 0}, {1, 1, 1}, {0.3f, 0.2f, 0.1f}, {0.1f, 0.1f, 0.1f});
  const GridRef g = sample_to_grid(length(identity()), d);
  for (int64_t k : {0, 4, 9})
    for (int64_t j : {0, 7})
      for (int64_t i : {0, 3, 9}) EXPECT_FLOAT_EQ(g->at(i, j, k), length(d.cell_center(i, j, k)));
}

TEST(Cache, RotatedDomainSamplesInTheRightPlace) {
  // A rotated domain holding a linear function reads it back exactly inside.
  const Domain d({0.2f, -0.4f, 0.1f}, {2, 1.5f, 1}, {0.4f, -0.7f, 1.1f}, {0.1f, 0.1f, 0.1f});
  const Field lin = identity() * Field(Vec3(1, -2, 0.5f)) + Field(0.3f);
  Probe got(grid_field(sample_to_grid(lin, d))), want(lin);
  for (const Vec3& u : test::random_points(300, 0.1f, 0.9f, 4)) {
    const Vec3 p = d.to_world(hadamard(u, d.lengths()));
    EXPECT_NEAR(got.s(p), want.s(p), 1e-4f);
  }
}

TEST(Cache, BackgroundOutsideTheDomain) {
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.25f, 0.25f, 0.25f});
  const Field c = grid_field(sample_to_grid(Field(7.0f) + x0() * Field(0.0f) + length(identity()), d, -3.0f));
  Probe p(c), g(grad(c));
  EXPECT_EQ(p.s({-0.01f, 0.5f, 0.5f}), -3.0f);
  EXPECT_EQ(p.s({0.5f, 1.01f, 0.5f}), -3.0f);
  EXPECT_EQ(p.s({0.5f, 0.5f, 50}), -3.0f);
  EXPECT_EQ(p.s({INFINITY, 0.5f, 0.5f}), -3.0f);  // infinitely far is outside
  // A NaN position is nowhere: it reads NaN, and so does its gradient, as arithmetic on
  // it would (it read the background once, which hid the NaN from what came after).
  EXPECT_TRUE(std::isnan(p.s({std::nanf(""), 0.5f, 0.5f})));
  const Vec3 nan_gradient = g.v({0.5f, std::nanf(""), 0.5f});
  EXPECT_TRUE(std::isnan(nan_gradient.x) && std::isnan(nan_gradient.y) && std::isnan(nan_gradient.z));
  EXPECT_EQ(g.v({2, 2, 2}), Vec3(0, 0, 0));
  EXPECT_NE(p.s({0.5f, 0.5f, 0.5f}), -3.0f);
  // Its bounds say so where the position may be NaN (log of x over [-1, 1]).
  Bound b;
  IntervalEvaluator(compile({compose(c, make_vector(log(x0()), 0.5f, 0.5f))}))
      .eval(Interval(-1, 1), Interval(0, 1), Interval(0, 1), &b);
  EXPECT_TRUE(b.nan);
  IntervalEvaluator(compile({compose(c, make_vector(exp(x0()), 0.5f, 0.5f))}))
      .eval(Interval(-1, 1), Interval(0, 1), Interval(0, 1), &b);
  EXPECT_FALSE(b.nan);
}

TEST(Cache, VectorCacheAndItsGradient) {
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  const Field v = make_vector(Field(2.0f) * x0() + x1(), x2() - x0(), Field(3.0f) * x1());
  const Field c = grid_field(sample_to_grid(v, d));
  Probe val(c), g(grad(c));
  for (const Vec3& p : test::random_points(50, -0.8f, 0.8f, 5)) {
    const Vec3 a = val.v(p);
    EXPECT_NEAR(a.x, 2 * p.x + p.y, 1e-5f);
    EXPECT_NEAR(a.z, 3 * p.y, 1e-5f);
    const Mat3 m = g.m(p);  // m[i][j] = d v_j / d x_i
    EXPECT_NEAR(m.m[0][0], 2, 1e-4f);
    EXPECT_NEAR(m.m[1][0], 1, 1e-4f);
    EXPECT_NEAR(m.m[0][1], -1, 1e-4f);
    EXPECT_NEAR(m.m[2][1], 1, 1e-4f);
    EXPECT_NEAR(m.m[1][2], 3, 1e-4f);
    EXPECT_NEAR(m.m[2][2], 0, 1e-4f);
  }
}

TEST(Cache, CubicInterpolationIsExactForQuadraticsAndCloseForSmoothFields) {
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  const Field q = x0() * x0() - Field(2.0f) * x1() * x2() + x2();
  Probe cubic(grid_field(sample_to_grid(q, d), Interpolation::Cubic)), want(q);
  for (const Vec3& p : test::random_points(200, -0.8f, 0.8f, 6)) EXPECT_NEAR(cubic.s(p), want.s(p), 2e-5f);
  // On a smooth non-polynomial field cubic beats linear by a wide margin.
  const Field s = sin(Field(3.0f) * x0()) * cos(Field(2.0f) * x1());
  const GridRef g = sample_to_grid(s, d);
  Probe lin(grid_field(g)), cub(grid_field(g, Interpolation::Cubic)), exact(s);
  double el = 0, ec = 0;
  for (const Vec3& p : test::random_points(400, -0.8f, 0.8f, 7)) {
    el = std::max(el, double(std::fabs(lin.s(p) - exact.s(p))));
    ec = std::max(ec, double(std::fabs(cub.s(p) - exact.s(p))));
  }
  EXPECT_LT(ec, el / 4);
}

TEST(Cache, CubicGradientMatchesFiniteDifferences) {
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0.1f, 0, 0.2f}, {0.1f, 0.1f, 0.1f});
  const Field s = sin(Field(3.0f) * x0()) * cos(Field(2.0f) * x1()) + x2();
  const Field c = grid_field(sample_to_grid(s, d), Interpolation::Cubic);
  Probe v(c), g(grad(c));
  for (const Vec3& p : test::random_points(50, -0.7f, 0.7f, 8)) {
    const Vec3 e = g.v(p);
    for (int a = 0; a < 3; ++a) EXPECT_TRUE(test::near_rel(e[a], test::fd(v, p, a, 0, 1e-3f), 5e-3f, 5e-3f));
  }
}

// A periodic grid (as fftnoise makes) repeats across space: shifting by the domain's length reads
// the same value, and between the last and first cell centres it interpolates across the
// seam rather than holding or dropping to the background.
TEST(Cache, PeriodicGridsTileSpaceAndInterpolateAcrossTheSeam) {
  const Domain d({0, 0, 0}, {2, 1, 1}, {0, 0, 0}, {0.125f, 0.125f, 0.125f});  // 16 x 8 x 8
  auto grid = std::make_shared<GridData>(d, 1, -5.0f);
  const float twopi = 6.2831853f;
  for (int64_t k = 0; k < grid->nz(); ++k)
    for (int64_t j = 0; j < grid->ny(); ++j)
      for (int64_t i = 0; i < grid->nx(); ++i) {
        const Vec3 c = d.cell_center(i, j, k);
        grid->mutable_data()[grid->offset(i, j, k)] =
            std::sin(twopi * c.x / 2) + std::cos(twopi * c.y) * std::sin(twopi * c.z);
      }
  grid->set_outside(Outside::Periodic);
  for (Interpolation interp : {Interpolation::Linear, Interpolation::Cubic}) {
    const Field f = grid_field(grid, interp);
    Probe v(f), g(grad(f));
    for (const Vec3& p : test::random_points(100, 0, 1, 11)) {
      const Vec3 q(2 * p.x, p.y, p.z);
      EXPECT_NEAR(v.s(q + Vec3(2, 0, 0)), v.s(q), 2e-5f);
      EXPECT_NEAR(v.s(q - Vec3(0, 3, 0)), v.s(q), 2e-5f);
      EXPECT_NEAR(v.s(q + Vec3(-4, 1, 7)), v.s(q), 5e-5f);
    }
    // Across the seam x = 0 (= 2): halfway between the last centre (1.9375) and the
    // first (0.0625) linear reads their mean.
    const Vec3 seam(0, 0.3125f, 0.4375f);
    if (interp == Interpolation::Linear) {
      const int64_t j = 2, k = 3;
      EXPECT_NEAR(v.s(seam), 0.5f * (grid->at(15, j, k) + grid->at(0, j, k)), 1e-6f);
    }
    // The interpolant's gradient is its derivative there too (no clamped zero slope).
    const float h = 1e-3f;
    const float fdx = (v.s(seam + Vec3(h, 0, 0)) - v.s(seam - Vec3(h, 0, 0))) / (2 * h);
    EXPECT_NEAR(g.v(seam).x, fdx, 2e-2f);
    EXPECT_GT(std::fabs(fdx), 1.0f);  // sin(pi x) has slope pi at 0
    EXPECT_TRUE(std::isnan(v.s({std::nanf(""), 0.5f, 0.5f})));
    EXPECT_EQ(v.s({INFINITY, 0.5f, 0.5f}), -5.0f);
  }
}

// An extrapolating cache continues its outermost cells' interpolant linearly, so an
// affine map (a rotation and a shift, as SELMA's maps are for rigid motion) reads back
// exactly everywhere, far outside the domain included, with its exact gradient, for
// both interpolations; a background cache holds, then drops to the background there.
TEST(Cache, ExtrapolatingCachesReproduceAffineMapsEverywhere) {
  const Domain d({-1, -0.5f, 0}, {2, 1.5f, 1}, {0.2f, -0.4f, 0.3f}, {0.1f, 0.125f, 0.1f});
  const Mat3 m = Mat3::from_rows({0.8f, -0.6f, 0.1f}, {0.6f, 0.8f, -0.2f}, {0.05f, 0.1f, 1.1f});
  const Vec3 b(0.3f, -1.2f, 0.7f);
  const Field affine =
      make_vector(Field(m.row(0).x) * x0() + Field(m.row(0).y) * x1() + Field(m.row(0).z) * x2() + Field(b.x),
                  Field(m.row(1).x) * x0() + Field(m.row(1).y) * x1() + Field(m.row(1).z) * x2() + Field(b.y),
                  Field(m.row(2).x) * x0() + Field(m.row(2).y) * x1() + Field(m.row(2).z) * x2() + Field(b.z));
  const GridRef grid = sample_to_grid(affine, d, 0.0f, Outside::Extrapolate);
  EXPECT_EQ(grid->outside(), Outside::Extrapolate);
  for (Interpolation interp : {Interpolation::Linear, Interpolation::Cubic}) {
    const Field f = grid_field(grid, interp);
    Probe v(f), g(grad(f));
    // Up to float rounding of the samples, which extrapolation amplifies in proportion
    // to the distance (here up to 30 cells).
    for (const Vec3& p : test::random_points(300, -4, 4, 21)) {
      const Vec3 want = m * p + b;
      const Vec3 got = v.v(p);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(got[c], want[c], 2e-5f * (1 + std::fabs(want[c])))
            << p.x << "," << p.y << "," << p.z << " " << int(interp);
      const Mat3 j = g.m(p);  // grad(v)[i][c] = d v_c / d x_i = m[c][i]
      for (int i = 0; i < 3; ++i)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(j.m[i][c], m.m[c][i], 1e-3f);  // mixed terms: rounding times d
    }
  }
  Probe held(grid_field(sample_to_grid(affine, d)));
  EXPECT_EQ(held.v({5, 5, 5}), Vec3(0, 0, 0));
  EXPECT_TRUE(std::isnan(Probe(grid_field(grid)).v({std::nanf(""), 0, 0}).y));  // NaN reads NaN here too
  // A curved field: outside, the gradient is the derivative of the extrapolated values
  // (central differences), mixed terms included; across the hull's faces it is
  // continuous.
  const Field wavy = sin(Field(3.0f) * x0()) * cos(Field(2.0f) * x1()) + x2() * x0();
  for (Interpolation interp : {Interpolation::Linear, Interpolation::Cubic}) {
    const Field f = grid_field(sample_to_grid(wavy, d, 0.0f, Outside::Extrapolate), interp);
    Probe v(f), g(grad(f));
    const float h = 1e-3f;
    for (const Vec3& p : test::random_points(200, -3, 3, 5)) {
      const Vec3 gr = g.v(p);
      for (int i = 0; i < 3; ++i) {
        Vec3 e(0, 0, 0);
        e[i] = h;
        EXPECT_NEAR(gr[i], (v.s(p + e) - v.s(p - e)) / (2 * h), 0.05f * (1 + std::fabs(gr[i])));
      }
    }
    // The face x = last centre, approached from both sides.
    const Vec3 centre = d.cell_center(d.cells()[0] - 1, 4, 3);
    const Vec3 across = d.world_to_index().a.row(0) / dot(d.world_to_index().a.row(0), d.world_to_index().a.row(0));
    EXPECT_NEAR(v.s(centre + 1e-4f * across), v.s(centre - 1e-4f * across), 1e-3f);
  }
}

TEST(Cache, CachewriteIsBitIdenticalOnOneAndTwoThreads) {
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0.1f, 0.2f, 0.3f}, {0.05f, 0.05f, 0.05f});
  const Field f =
      Field(0.7f) - length(identity()) + abs(compose(fractal_sum(perlin(), 4, 2, 2, 0.5f), normalize(identity())));
  set_thread_count(1);
  const GridRef a = sample_to_grid(f, d);
  set_thread_count(2);
  const GridRef b = sample_to_grid(f, d);
  set_thread_count(0);
  ASSERT_EQ(a->value_count(), b->value_count());
  EXPECT_EQ(std::memcmp(a->data(), b->data(), a->value_count() * sizeof(float)), 0);
}

TEST(Cache, SnapshotsSurviveRewrites) {
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.5f, 0.5f, 0.5f});
  Cache c(d, FieldType::Scalar);
  c.write(Field(1.0f));
  const Field first = c.read();
  c.write(c.read() + Field(1.0f));  // reads the old snapshot while writing the new
  EXPECT_EQ(evaluate(first, {0.5f, 0.5f, 0.5f}).scalar(), 1.0f);
  EXPECT_EQ(evaluate(c.read(), {0.5f, 0.5f, 0.5f}).scalar(), 2.0f);
  EXPECT_THROW(c.write(identity()), Error);  // a vectorfield into a scalarcache
}

TEST(Cache, AllocationLimitIsCheckedBeforeAllocating) {
  // A dense cache is allocated at its declaration (sparse ones: sparse_cache_test.cpp).
  GridOptions dense;
  dense.storage = Storage::Dense;
  const Domain huge({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {1e-4f, 1e-4f, 1e-4f});  // 10^12 cells
  try {
    Cache c(huge, FieldType::Vector, Vec3(0.0f), Outside::Background, dense);
    FAIL() << "allocated 12 TB";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("vectorcache"), std::string::npos) << m;
    EXPECT_NE(m.find("10000x10000x10000"), std::string::npos) << m;
    EXPECT_NE(m.find("TiB"), std::string::npos) << m;
    EXPECT_NE(m.find("memory limit"), std::string::npos) << m;
  }
  set_memory_limit_bytes(1 << 20);
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.01f, 0.01f, 0.01f});
  EXPECT_THROW(Cache(d, FieldType::Scalar, 0.0f, Outside::Background, dense), Error);
  set_memory_limit_bytes(0);
  EXPECT_NO_THROW(Cache(d, FieldType::Scalar, 0.0f, Outside::Background, dense));
}

TEST(Cache, MatrixFieldsAreRejectedClearly) {
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.5f, 0.5f, 0.5f});
  EXPECT_THROW(sample_to_grid(grad(identity()), d), Error);
}

}  // namespace
}  // namespace felt
