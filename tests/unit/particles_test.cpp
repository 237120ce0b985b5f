// Particles (src/particles): kernel sums against brute force, their derivatives, bounds
// and integrals; gridless against rasterised; .ply and .vdb round trips; wisps'
// determinism, counts, sphere and heavy tail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "field/eval_interval.h"
#include "geom/mesh_io.h"
#include "grid/cache.h"
#include "grid/sampler.h"
#include "grid/vdb_io.h"
#include "particles/kernel.h"
#include "particles/particle_field.h"
#include "particles/particle_io.h"
#include "particles/wisps.h"
#include "test_paths.h"
#include "test_util.h"
#include "util/error.h"

namespace felt {
namespace {

const bool kFull = test::full_size();

// Particles in [0, 1]^3 with radii 0.05..0.15 and densities in [-0.5, 1.5].
ParticleSet test_particles(size_t n, uint32_t seed = 5) {
  ParticleSet p;
  p.positions = test::random_points(n, 0, 1, seed);
  std::vector<float> r(n), d(n);
  std::vector<Vec3> v(n);
  for (uint32_t i = 0; i < n; ++i) {
    r[i] = 0.05f + 0.1f * unit_float(hash32(seed, i, 7));
    d[i] = -0.5f + 2.0f * unit_float(hash32(seed, i, 8));
    v[i] = Vec3(d[i], 1 - d[i], 2 * d[i]);
  }
  p.set_scalar("radius", r);
  p.set_scalar("density", d);
  p.set_vector("velocity", v);
  return p;
}

// The kernel sum and its gradient, brute force in double: the independent computation.
struct Brute {
  double value = 0;
  double grad[3] = {};
  double hessian[3][3] = {};
};
Brute brute(const ParticleSet& p, const Vec3& x) {
  Brute b;
  const auto& r = p.scalar("radius");
  const auto& d = p.scalar("density");
  for (size_t i = 0; i < p.count(); ++i) {
    const double dx[3] = {double(x.x) - p.positions[i].x, double(x.y) - p.positions[i].y,
                          double(x.z) - p.positions[i].z};
    const double s2 = (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]) / (double(r[i]) * r[i]);
    if (s2 >= 1) continue;
    const double t = 1 - s2;
    b.value += d[i] * t * t * t;
    const double ih = 1 / (double(r[i]) * r[i]);
    for (int a = 0; a < 3; ++a) {
      b.grad[a] += d[i] * 3 * t * t * (-2 * dx[a] * ih);
      // d/dx_c of -6 t^2 ih dx_a
      for (int c = 0; c < 3; ++c)
        b.hessian[a][c] += d[i] * (24 * t * ih * ih * dx[a] * dx[c] - (a == c ? 6 * t * t * ih : 0));
    }
  }
  return b;
}

TEST(ParticleField, EqualsTheSumOfItsKernels) {
  const ParticleSet p = test_particles(2000);
  test::Probe f(particle_field(p, "density", 0));
  test::Probe g(grad(particle_field(p, "density", 0)));
  int nonzero = 0;
  for (const Vec3& x : test::random_points(500, -0.2f, 1.2f, 11)) {
    const Brute b = brute(p, x);
    EXPECT_NEAR(f.s(x), b.value, 2e-5 * (1 + std::fabs(b.value))) << x.x << " " << x.y << " " << x.z;
    const Vec3 gx = g.v(x);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(gx[a], b.grad[a], 2e-4 * (1 + std::fabs(b.grad[a])));
    nonzero += b.value != 0;
  }
  EXPECT_GT(nonzero, 200);  // the points do land among the particles
}

// The gradient against central differences of the values; the Hessian against the
// double-precision sum (central differences of the gradient are too coarse for it near
// support edges, where the kernel's third derivative jumps by ~1/r^3).
TEST(ParticleField, GradientMatchesCentralDifferencesAndTheHessianTheSum) {
  const ParticleSet p = test_particles(500);
  const Field f = particle_field(p, "density", 0);
  test::Probe fp(f), gp(grad(f)), hp(grad(grad(f)));
  for (const Vec3& x : test::random_points(100, 0.1f, 0.9f, 12)) {
    const Vec3 g = gp.v(x);
    const Mat3 h = hp.m(x);
    const Brute b = brute(p, x);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(g[a], test::fd(fp, x, a, 0, 1e-3f), 2e-2f * (1 + std::fabs(g[a])));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(h.m[a][c], b.hessian[a][c], 1e-4 * (1 + std::fabs(b.hessian[a][c])));
    }
  }
}

TEST(ParticleField, VectorAttributeSumsPerComponent) {
  const ParticleSet p = test_particles(300);
  test::Probe v(particle_field(p, "velocity", 0)), s(particle_field(p, "density", 0));
  test::Probe gv(grad(particle_field(p, "velocity", 0))), gs(grad(particle_field(p, "density", 0)));
  // velocity = (d, 1 - d, 2d) per particle, so its sum is (S, W - S, 2S) with W the kernels' sum.
  ParticleSet ones = p;
  ones.scalars["density"].assign(p.count(), 1.0f);
  test::Probe w(particle_field(ones, "density", 0));
  for (const Vec3& x : test::random_points(200, 0, 1, 13)) {
    const Vec3 got = v.v(x);
    EXPECT_EQ(got.x, s.s(x));  // the same sum, the same bits
    EXPECT_NEAR(got.y, w.s(x) - s.s(x), 1e-4f);
    EXPECT_NEAR(got.z, 2 * s.s(x), 2e-5f);
    const Mat3 j = gv.m(x);
    const Vec3 g = gs.v(x);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(j.m[a][0], g[a]);
  }
}

TEST(ParticleField, IntegralIsTheSumOfMasses) {
  const ParticleSet p = test_particles(200);
  const Field f = particle_field(p, "density", 0);
  double mass = 0;
  for (size_t i = 0; i < p.count(); ++i) mass += p.scalar("density")[i] * kernel_volume(p.scalar("radius")[i]);
  const auto* leaf = dynamic_cast<const ParticleField*>(f.node()->payload().leaf.get());
  ASSERT_NE(leaf, nullptr);
  EXPECT_NEAR(leaf->mass(0), mass, 1e-9 * std::fabs(mass) + 1e-12);
  const int n = kFull ? 160 : 80;
  const Domain d = Domain::with_cells(Vec3(-0.2f), Vec3(1.4f), Vec3(0), {n, n, n});
  const double integral = integrate(f, d);
  // Midpoint rule on a C^2 integrand: error O(h^2), here well under 1% of the absolute mass.
  double absolute = 0;
  for (size_t i = 0; i < p.count(); ++i)
    absolute += std::fabs(p.scalar("density")[i]) * kernel_volume(p.scalar("radius")[i]);
  EXPECT_NEAR(integral, mass, 0.003 * absolute) << integral << " vs " << mass;
}

TEST(ParticleField, RasterisedAgreesWithGridlessWithinTheInterpolationError) {
  const ParticleSet p = test_particles(300);
  const Field f = particle_field(p, "density", 0);
  test::Probe gridless(f);
  double err[2] = {};
  const int base = kFull ? 48 : 24;
  for (int level = 0; level < 2; ++level) {
    const int n = base << level;
    const Domain d = Domain::with_cells(Vec3(-0.2f), Vec3(1.4f), Vec3(0), {n, n, n});
    const GridRef g = sample_to_grid(f, d);
    test::Probe raster(grid_field(g));
    for (const Vec3& x : test::random_points(400, 0, 1, 14))
      err[level] = std::max(err[level], double(std::fabs(raster.s(x) - gridless.s(x))));
    // At the cell centres the cache holds the gridless values (to the rounding of the
    // centre's position).
    for (int c = 0; c < 20; ++c) {
      const int64_t i = (7 * c) % n, j = (11 * c + 3) % n, k = (5 * c + 1) % n;
      EXPECT_NEAR(g->at(i, j, k), gridless.s(d.cell_center(i, j, k)), 1e-5f);
    }
  }
  // Trilinear interpolation of a C^2 field: the error falls as h^2 (a factor 4 per
  // halving; at least 2.5 here, where the smallest kernels span only a few cells).
  EXPECT_LT(err[1], err[0] / 2.5) << err[0] << " " << err[1];
  EXPECT_LT(err[1], kFull ? 0.1 : 0.3);
}

TEST(ParticleField, BoundsHoldAndAreExactlyZeroAwayFromParticles) {
  const ParticleSet p = test_particles(1000);
  const Field f = particle_field(p, "density", 0);
  const auto* leaf = dynamic_cast<const ParticleField*>(f.node()->payload().leaf.get());
  test::Probe probe(f);
  const auto centres = test::random_points(60, -0.1f, 1.1f, 15);
  for (size_t b = 0; b < centres.size(); ++b) {
    const float half = b % 3 == 0 ? 0.01f : (b % 3 == 1 ? 0.08f : 0.4f);  // per-particle, per-cell and per-brick paths
    const Bound x{Interval(centres[b].x - half, centres[b].x + half)},
        y{Interval(centres[b].y - half, centres[b].y + half)}, z{Interval(centres[b].z - half, centres[b].z + half)};
    Bound out;
    leaf->bounds(x, y, z, &out);
    for (const Vec3& q : test::random_points(200, -1, 1, uint32_t(100 + b))) {
      const float v = probe.s(centres[b] + q * half);
      EXPECT_GE(v, out.v.lo) << b;
      EXPECT_LE(v, out.v.hi) << b;
    }
  }
  Bound out;
  leaf->bounds(Bound{Interval(3, 4)}, Bound{Interval(0, 1)}, Bound{Interval(0, 1)}, &out);
  EXPECT_EQ(out.v.lo, 0.0f);
  EXPECT_EQ(out.v.hi, 0.0f);
  // A small box far (but within the index) from the few particles of a sparse set: exactly 0.
  ParticleSet two;
  two.positions = {Vec3(0, 0, 0), Vec3(1, 1, 1)};
  two.set_scalar("radius", {0.1f, 0.1f});
  two.set_scalar("density", {1, 1});
  const Field t = particle_field(two, "density", 0);
  t.node()->payload().leaf->bounds(Bound{Interval(0.5f, 0.52f)}, Bound{Interval(0.5f, 0.52f)},
                                   Bound{Interval(0.5f, 0.52f)}, &out);
  EXPECT_EQ(out.v.hi, 0.0f);
  // The interval evaluator sees the leaf's bounds through the whole graph.
  const Tape prog = compile({t * 2.0f + 1.0f});
  IntervalEvaluator ie(prog);
  Bound res[1];
  ie.eval(Interval(0.5f, 0.52f), Interval(0.5f, 0.52f), Interval(0.5f, 0.52f), res);
  EXPECT_EQ(res[0].v.lo, 1.0f);
  EXPECT_EQ(res[0].v.hi, 1.0f);
}

TEST(ParticleField, RejectsBadParticles) {
  ParticleSet p;
  p.positions = {Vec3(0, 0, 0), Vec3(NAN, 0, 0)};
  EXPECT_THROW(particle_field(p, "density", 0.1f), Error);  // no density attribute, and a NaN
  p.positions[1] = Vec3(1, 0, 0);
  EXPECT_THROW(particle_field(p, "density", 0.0f), Error);  // no radius
  p.set_scalar("radius", {0.1f, -1.0f});
  p.set_scalar("density", {1, 1});
  EXPECT_THROW(particle_field(p, "density", 0.0f), Error);           // a negative radius
  EXPECT_NO_THROW(particle_field(p, "density", 0.2f));               // radius = overrides it
  EXPECT_THROW(p.set_scalar("velocity", {1}), Error);                // wrong size
  EXPECT_THROW(p.set_scalar("two words", {1, 1}), Error);            // a name a .ply header cannot hold
  EXPECT_THROW(p.set_vector("density", {Vec3(0), Vec3(0)}), Error);  // already a scalar
}

// Radii far below the spacing and particles far apart coarsen the index's cells (its
// count was once converted from a float past int64's range); the values stay the
// kernel sum's. Beyond the documented ranges they are refused by name.
TEST(ParticleField, ExtremeRadiiAndExtentsIndexOrAreRefused) {
  ParticleSet p;
  p.positions = {Vec3(0, 0, 0), Vec3(1e17f, -1e17f, 1e17f), Vec3(0.5f, 0, 0)};
  p.set_scalar("density", {1, 2, 3});
  for (float radius : {kLeastParticleRadius, 0.25f, 0.6f, kMostParticleRadius}) {
    p.set_scalar("radius", {radius, radius, radius});
    test::Probe f(particle_field(p, "density", 0));
    for (const Vec3& x : {Vec3(0, 0, 0), Vec3(0.3f, 0.05f, 0), Vec3(0.5f, 0, 0), Vec3(1e17f, -1e17f, 1e17f)}) {
      const Brute b = brute(p, x);
      EXPECT_NEAR(f.s(x), b.value, 2e-5 * (1 + std::fabs(b.value))) << radius << " at " << x.x;
    }
    if (radius < 0.25f) {
      EXPECT_EQ(f.s(Vec3(0, 0, 0)), 1.0f);  // its own kernel's centre alone
    }
  }
  for (float radius : {kLeastParticleRadius / 2, kMostParticleRadius * 2, 1e-30f})
    EXPECT_THROW(particle_field(p, "density", radius), Error) << radius;
  p.positions[1] = Vec3(0, 3e38f, 0);
  EXPECT_THROW(particle_field(p, "density", 0.1f), Error);
}

class ParticleFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(FELT_TEST_TMPDIR) /
           ("particles_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

void expect_same(const ParticleSet& a, const ParticleSet& b, float position_tolerance) {
  ASSERT_EQ(a.count(), b.count());
  for (size_t i = 0; i < a.count(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(a.positions[i][k], b.positions[i][k], position_tolerance) << i;
  ASSERT_EQ(a.scalars.size(), b.scalars.size());
  ASSERT_EQ(a.vectors.size(), b.vectors.size());
  for (const auto& [name, v] : a.scalars) EXPECT_EQ(v, b.scalar(name)) << name;
  for (const auto& [name, v] : a.vectors) {
    const auto& w = b.vector(name);
    for (size_t i = 0; i < v.size(); ++i) EXPECT_TRUE(v[i] == w[i]) << name << " " << i;
  }
}

TEST_F(ParticleFiles, PlyAndVdbRoundTripsKeepEveryAttribute) {
  ParticleSet p = test_particles(5000);
  p.set_vector("color", std::vector<Vec3>(p.count(), Vec3(0.25f, 0.5f, 1)));
  p.set_scalar("id", std::vector<float>(p.count(), 3));
  const std::string ply = (dir_ / "p.ply").string(), vdb = (dir_ / "p.vdb").string();
  write_particles(ply, p);
  expect_same(p, read_particles(ply), 0);  // binary float32: exact
  write_particles(vdb, p, "cloud");
  // Positions go through voxel-relative offsets: within float rounding of the unit box.
  expect_same(p, read_particles(vdb, "cloud"), 2e-7f);
  EXPECT_THROW(read_particles(vdb, "nothere"), Error);
  EXPECT_THROW(read_particles((dir_ / "missing.vdb").string()), Error);
  EXPECT_THROW(write_particles((dir_ / "p.txt").string(), p), Error);
}

// OpenVDB adds point attributes one at a time at a cost growing with those present:
// 20000 of them took minutes to write, so sets carry at most kMostParticleAttributes.
TEST_F(ParticleFiles, AttributeCountsAreBoundedByTheirCost) {
  ParticleSet p;
  p.positions = {Vec3(0, 0, 0), Vec3(1, 0.5f, 0.25f)};
  for (size_t i = 0; i + 1 < kMostParticleAttributes; ++i) p.set_scalar("a" + std::to_string(i), {float(i), 0.5f});
  p.set_vector("w", {Vec3(1, 2, 3), Vec3(4, 5, 6)});
  const std::string vdb = (dir_ / "many.vdb").string(), ply = (dir_ / "many.ply").string();
  write_particles(vdb, p);
  expect_same(p, read_particles(vdb), 2e-7f);
  EXPECT_THROW(p.set_scalar("one_more", {0, 0}), Error);
  p.set_scalar("a0", {7, 7});  // replacing one is not adding one
  write_particles(ply, p);     // the vector's components come back as one vector
  expect_same(p, read_particles(ply), 0);
  Mesh more;  // a .ply of more properties is refused on reading
  more.vertices = p.positions;
  for (size_t i = 0; i <= kMostParticleAttributes; ++i) more.attributes["b" + std::to_string(i)] = {1, 2};
  write_mesh(ply, more);
  EXPECT_THROW(read_particles(ply), Error);
  p.scalars["one_more"] = {0, 0};  // past set_scalar's check: writing refuses it
  EXPECT_THROW(write_particles((dir_ / "more.vdb").string(), p), Error);
}

TEST_F(ParticleFiles, CorruptFilesAreRefusedWithAMessage) {
  const ParticleSet p = test_particles(3000);
  for (const char* name : {"c.vdb", "c.ply"}) {
    const std::string path = (dir_ / name).string();
    write_particles(path, p);
    const auto size = std::filesystem::file_size(path);
    for (const double keep : {0.9, 0.5, 0.1}) {
      std::filesystem::resize_file(path, std::uintmax_t(double(size) * keep));
      EXPECT_THROW(read_particles(path), Error) << name << " cut to " << keep;
    }
  }
}

// Damaged bytes anywhere in a point grid: each read either succeeds (a value changed)
// or throws felt::Error; none crashes (this test runs under the sanitizers too).
TEST_F(ParticleFiles, DamagedPointGridsNeverCrash) {
  const ParticleSet p = test_particles(500);
  const std::string good = (dir_ / "good.vdb").string(), bad = (dir_ / "bad.vdb").string();
  write_particles(good, p);
  std::vector<char> bytes(std::filesystem::file_size(good));
  std::ifstream(good, std::ios::binary).read(bytes.data(), std::streamsize(bytes.size()));
  int refused = 0;
  for (uint32_t t = 0; t < (kFull ? 300u : 40u); ++t) {
    std::vector<char> damaged = bytes;
    const size_t at = size_t(hash32(77, t) % uint32_t(damaged.size()));
    damaged[at] = char(damaged[at] ^ char(1 + hash32(78, t) % 255));
    std::ofstream(bad, std::ios::binary | std::ios::trunc).write(damaged.data(), std::streamsize(damaged.size()));
    try {
      const ParticleSet q = read_particles(bad);
      EXPECT_LE(q.count(), p.count() * 2);
    } catch (const Error&) { ++refused; }
  }
  EXPECT_GT(refused, 0);
}

TEST_F(ParticleFiles, VdbUsesHoudinisNames) {
  ParticleSet p = test_particles(100);
  write_particles((dir_ / "h.vdb").string(), p);
  const auto grids = vdb_grid_info((dir_ / "h.vdb").string());
  ASSERT_EQ(grids.size(), 1u);
  EXPECT_EQ(grids[0].name, "points");
  // The file stores pscale and v (FELT reads them back as radius and velocity).
  const ParticleSet back = read_particles((dir_ / "h.vdb").string());
  EXPECT_TRUE(back.has("radius") && back.has("velocity") && back.has("density"));
  EXPECT_FALSE(back.has("pscale") || back.has("felt_order"));
}

// ---- wisps ----

ParticleSet one_guide(Vec3 c, float r) {
  ParticleSet g;
  g.positions = {c};
  g.set_scalar("radius", {r});
  return g;
}

TEST(Wisps, EveryChildIsRasterisedAndItsMassKept) {
  WispParams w;
  w.children = 100000;
  w.octaves = 4;
  const WispGenerator gen(one_guide(Vec3(0), 1), w, 0);
  const Domain d = Domain::with_cells(Vec3(-4), Vec3(8), Vec3(0), {40, 40, 40});
  WispStats stats;
  const GridRef g = rasterize_wisps(gen, d, &stats);
  EXPECT_EQ(stats.generated, w.children);
  EXPECT_EQ(stats.rasterised, w.children);
  EXPECT_EQ(stats.clipped, 0);
  const double mass = 4.0 / 3.0 * M_PI;  // density 1 over the unit sphere
  EXPECT_NEAR(stats.mass, mass, 1e-6 * mass);
  EXPECT_NEAR(integrate(grid_field(g), d), mass, 1e-5 * mass);
  // A domain that holds half of it: the children outside are counted, not splatted.
  const Domain half = Domain::with_cells(Vec3(0, -4, -4), Vec3(4, 8, 8), Vec3(0), {20, 40, 40});
  rasterize_wisps(gen, half, &stats);
  EXPECT_GT(stats.clipped, w.children / 3);
  EXPECT_LT(stats.clipped, 2 * w.children / 3);
  EXPECT_EQ(stats.rasterised + stats.clipped, w.children);
}

TEST(Wisps, WithoutNoiseOrJumpsChildrenLieOnTheGuidesSphere) {
  WispParams w;
  w.children = 20000;
  w.octaves = 0, w.levy = 0, w.amplitude = 0.7f, w.corr = 0.8f;
  const Vec3 c(1, 2, 3);
  const WispGenerator gen(one_guide(c, 0.5f), w, 0);
  std::vector<Vec3> x(kWalkLength);
  for (int64_t first = 0; first < w.children; first += kWalkLength) {
    const int64_t count = std::min(kWalkLength, w.children - first);
    gen.children(0, first, count, x.data());
    for (int64_t i = 0; i < count; ++i) ASSERT_NEAR(length(x[size_t(i)] - c) / 0.5f, 1.0f, 1e-5f) << first + i;
  }
}

TEST(Wisps, ConsecutiveDirectionsHaveMeanCosineCorr) {
  for (const float corr : {0.0f, 0.5f, 0.9f}) {
    WispParams w;
    w.children = kWalkLength * 8;
    w.octaves = 0, w.corr = corr;
    const WispGenerator gen(one_guide(Vec3(0), 1), w, 0);
    std::vector<Vec3> d(kWalkLength);
    std::vector<float> r(kWalkLength);
    double cosines = 0, mean[3] = {};
    int64_t pairs = 0;
    for (int64_t b = 0; b < 8; ++b) {
      gen.sphere_points(0, b * kWalkLength, kWalkLength, d.data(), r.data());
      for (size_t i = 0; i < d.size(); ++i) {
        for (int a = 0; a < 3; ++a) mean[a] += d[i][a];
        if (i > 0) cosines += dot(d[i], d[i - 1]), ++pairs;
      }
    }
    EXPECT_NEAR(cosines / double(pairs), corr, 0.02) << corr;
    // Every child is still uniform on the sphere: the walk's steps are isotropic. (A
    // correlated walk wanders slowly, so its mean converges slowly: 8 walks at 0.9.)
    for (double m : mean) EXPECT_NEAR(m / double(w.children), 0.0, corr > 0.8f ? 0.15 : 0.03) << corr;
  }
}

TEST(Wisps, LevyJumpsHaveTheParetoTailAskedFor) {
  WispParams w;
  w.children = 200000;
  w.octaves = 0, w.levy = 0.5f, w.levyalpha = 1.5f, w.seed = 9;
  const WispGenerator gen(one_guide(Vec3(0), 1), w, 0);
  std::vector<Vec3> d(kWalkLength);
  std::vector<float> r(kWalkLength);
  std::vector<double> jumps;
  for (int64_t first = 0; first < w.children; first += kWalkLength) {
    const int64_t count = std::min(kWalkLength, w.children - first);
    gen.sphere_points(0, first, count, d.data(), r.data());
    for (int64_t i = 0; i < count; ++i) jumps.push_back((double(r[size_t(i)]) - 1) / w.levy);
  }
  std::sort(jumps.begin(), jumps.end());
  // Kolmogorov-Smirnov against P(J <= x) = 1 - (1 + x)^-alpha: D below the 1% critical value.
  const double n = double(jumps.size());
  double D = 0;
  for (size_t i = 0; i < jumps.size(); ++i) {
    const double F = 1 - std::pow(1 + jumps[i], -double(w.levyalpha));
    D = std::max({D, std::fabs(F - double(i) / n), std::fabs(F - double(i + 1) / n)});
  }
  EXPECT_LT(D, 1.63 / std::sqrt(n)) << D;
  // Hill's estimator of the tail index from the largest 1%: 1.5 within 10%.
  const size_t k = jumps.size() / 100;
  double hill = 0;
  const double threshold = 1 + jumps[jumps.size() - 1 - k];
  for (size_t i = jumps.size() - k; i < jumps.size(); ++i) hill += std::log((1 + jumps[i]) / threshold);
  EXPECT_NEAR(double(k) / hill, 1.5, 0.15);
  // The tail is heavy: beyond 100 jump scales lie 100^-1.5 = 0.1% of the children (a
  // Gaussian's would be none).
  const double beyond = double(jumps.end() - std::upper_bound(jumps.begin(), jumps.end(), 99.0)) / n;
  EXPECT_NEAR(beyond, 1e-3, 3e-4);
}

TEST(Wisps, RejectsBadParameters) {
  WispParams w;
  w.corr = 1.5f;
  EXPECT_THROW(WispGenerator(one_guide(Vec3(0), 1), w, 0), Error);
  w.corr = 0;
  w.octaves = -1;
  EXPECT_THROW(WispGenerator(one_guide(Vec3(0), 1), w, 0), Error);
  w.octaves = 2;
  ParticleSet no_radius;
  no_radius.positions = {Vec3(0)};
  EXPECT_THROW(WispGenerator(no_radius, w, 0), Error);
  EXPECT_NO_THROW(WispGenerator(no_radius, w, 0.5f));
}

}  // namespace
}  // namespace felt
