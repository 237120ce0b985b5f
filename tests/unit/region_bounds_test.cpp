// Regions of space and their bounds (field/region_bounds.h): the subdivision visits a
// partition of the lattice whatever the thread count, boxes hold the points consumers
// compute, and the renderer's constant zones give the evaluator's bits without it.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <set>
#include <tuple>

#include "field/evaluate.h"
#include "field/region_bounds.h"
#include "noise/noise_fields.h"
#include "render/empty_space.h"
#include "render/renderer.h"
#include "util/thread_count.h"

namespace felt {
namespace {

using Leaf = std::tuple<int64_t, int64_t, int64_t, int64_t, int64_t, int64_t>;

// The regions a subdivision stops at, when it splits every region it may.
std::set<Leaf> leaves(const RegionBounds& regions, int64_t top, int64_t unit) {
  std::set<Leaf> out;
  std::mutex m;
  regions.subdivide(top, unit, [&](const RegionBounds::Region& region) {
    const CellRange& r = region.cells;
    for (int a = 0; a < 3; ++a)
      if (r.extent(a) > unit) return RegionBounds::Next::Split;
    const std::lock_guard<std::mutex> lock(m);
    EXPECT_TRUE(out.insert({r.lo[0], r.lo[1], r.lo[2], r.hi[0], r.hi[1], r.hi[2]}).second) << "visited twice";
    return RegionBounds::Next::Done;
  });
  return out;
}

TEST(RegionBounds, SubdivisionPartitionsTheLatticeAlikeOnAnyThreadCount) {
  const Tape tape = compile({identity()});
  const Domain lattice = Domain::with_cells({0, 0, 0}, {1, 2, 3}, {0.1f, 0.2f, 0.3f}, {37, 5, 70});
  const RegionBounds regions(tape, lattice, Sites::CellCentres);
  for (const int64_t unit : {1, 4, 8}) {
    set_thread_count(1);
    const std::set<Leaf> one = leaves(regions, 32, unit);
    set_thread_count(2);
    const std::set<Leaf> two = leaves(regions, 32, unit);
    set_thread_count(0);
    EXPECT_EQ(one, two);
    // Every cell in exactly one leaf, each leaf at most `unit` cells a side, aligned to it.
    std::vector<int> covered(size_t(lattice.cell_count()), 0);
    for (const auto& [x0, y0, z0, x1, y1, z1] : one) {
      EXPECT_EQ(x0 % unit, 0);
      EXPECT_EQ(y0 % unit, 0);
      EXPECT_EQ(z0 % unit, 0);
      for (int64_t k = z0; k < z1; ++k)
        for (int64_t j = y0; j < y1; ++j)
          for (int64_t i = x0; i < x1; ++i) ++covered[size_t((k * 5 + j) * 37 + i)];
    }
    for (const int c : covered) ASSERT_EQ(c, 1) << "unit " << unit;
  }
}

TEST(RegionBounds, StopAllEndsTheSearch) {
  const Tape tape = compile({identity()});
  const RegionBounds regions(tape, Domain::with_cells({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {64, 64, 64}),
                             Sites::WholeCells);
  std::atomic<int> visits{0};
  regions.subdivide(64, 1, [&](const RegionBounds::Region& r) {
    ++visits;
    return r.cells.single() ? RegionBounds::Next::StopAll : RegionBounds::Next::Split;
  });
  // Down one branch to a single cell (7 levels), plus what other threads had begun.
  EXPECT_LT(visits.load(), 200);
}

TEST(RegionBounds, BoxesHoldTheCentresAndTheBoundsTheValues) {
  // A rotated lattice far from the origin: cell_center's roundings are largest there.
  const Domain lattice = Domain::with_cells({1000, -700, 30}, {3, 2, 1}, {0.4f, -0.2f, 0.9f}, {31, 17, 9});
  const Field x = identity();
  const Field f = dot(x, Field(Vec3(1, 2, -3))) + Field(0.1f) * perlin();
  const Tape tape = compile({f});
  const RegionBounds regions(tape, lattice, Sites::CellCentres);
  const auto ev = make_box_evaluator(tape);
  const CellRange r{{3, 2, 1}, {20, 9, 8}};
  Bound b;
  regions.bound(*ev, r, &b);
  const WorldBox box = regions.box(r);
  for (int64_t k = r.lo[2]; k < r.hi[2]; ++k)
    for (int64_t j = r.lo[1]; j < r.hi[1]; ++j)
      for (int64_t i = r.lo[0]; i < r.hi[0]; ++i) {
        const Vec3 p = lattice.cell_center(i, j, k);
        ASSERT_TRUE(box.contains(p));
        const float v = evaluate(f, p).scalar();
        ASSERT_TRUE(b.v.lo <= v && v <= b.v.hi);
      }
  // The padding is the rule's, no more: the exact hull of the centres (in double),
  // widened by 2^-20 of the magnitudes that enter each coordinate.
  for (int i = 0; i < 3; ++i) {
    double lo = INFINITY, hi = -INFINITY, magnitude = std::fabs(double(lattice.origin()[i]));
    for (int c = 0; c < 8; ++c) {
      double w = lattice.origin()[i];
      for (int j = 0; j < 3; ++j) {
        const double h = lattice.cell_size()[j];
        w += double(lattice.rotation().m[i][j]) * (double((c >> j) & 1 ? r.hi[size_t(j)] - 1 : r.lo[size_t(j)]) + 0.5) *
             h;
      }
      lo = std::min(lo, w), hi = std::max(hi, w);
    }
    for (int j = 0; j < 3; ++j)
      magnitude += std::fabs(double(lattice.rotation().m[i][j])) * (double(r.hi[size_t(j)]) - 0.5) *
                   double(lattice.cell_size()[j]);
    const double pad = magnitude / (1 << 20);
    // Rounded outward to float: below (above) by at most two of its ulps.
    const double ulp = std::fabs(double(box.lo[i])) * 0x1p-23;
    EXPECT_LE(double(box.lo[i]), lo - pad) << "axis " << i;
    EXPECT_GE(double(box.lo[i]), lo - pad - 2 * ulp) << "axis " << i;
    EXPECT_GE(double(box.hi[i]), hi + pad) << "axis " << i;
    EXPECT_LE(double(box.hi[i]), hi + pad + 2 * ulp) << "axis " << i;
  }
  // upperbound's box: a domain's hull.
  const WorldBox hull = padded_hull(Domain({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {1, 1, 1}));
  EXPECT_LT(hull.lo.x, -1.0f);
  EXPECT_GT(hull.lo.x, -1.00001f);
}

// The pyroclastic sphere of the default scene: its density is 12 wherever the level
// set's bound is >= 0.1, which the bounds prove inside r < 0.9 whatever the noise.
Field pyroclastic_density() {
  const Field x = identity();
  const Field r = sqrt(dot(x, x));
  const Field noise = fractal_sum(perlin(), 5, 2, 2, 0.5f);
  const Field levelset = Field(1.0f) - r + Field(0.45f) * abs(compose(noise, x / r));
  return Field(12.0f) * clamp(levelset * Field(10.0f), Field(0.0f), Field(1.0f));
}

TEST(RegionBounds, TheDefaultSpheresInteriorIsConstant) {
  const Field density = pyroclastic_density();
  const Tape tape = compile({density});
  const Domain bounds({-1.6f, -1.6f, -1.6f}, {3.2f, 3.2f, 3.2f}, {0, 0, 0}, {0.02f, 0.02f, 0.02f});
  const EmptySpace zones(tape, bounds, 0.08f);
  const int64_t* n = zones.zones();
  ASSERT_EQ(n[0], 40);
  int64_t inner = 0;
  for (int64_t k = 0; k < n[2]; ++k)
    for (int64_t j = 0; j < n[1]; ++j)
      for (int64_t i = 0; i < n[0]; ++i) {
        // The zone's farthest corner from the centre.
        float far = 0;
        for (int c = 0; c < 8; ++c) {
          const Vec3 p(-1.6f + 0.08f * float(i + (c & 1)), -1.6f + 0.08f * float(j + (c >> 1 & 1)),
                       -1.6f + 0.08f * float(k + (c >> 2 & 1)));
          far = std::max(far, length(p));
        }
        const Bound& b = zones.zone_bounds()[size_t((k * n[1] + j) * n[0] + i)];
        if (far < 0.85f) {
          ++inner;
          EXPECT_TRUE(is_constant(b) && b.v.lo == 12.0f) << i << " " << j << " " << k;
        }
      }
  EXPECT_GT(inner, 3000);
  // And constant_at answers the evaluator's bits there, and nothing where it cannot know.
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(0.3f, -0.2f, 0.5f), Vec3(-0.61f, 0.1f, 0.2f)}) {
    float v = 0;
    ASSERT_TRUE(zones.constant_at(p, &v));
    EXPECT_EQ(v, evaluate(density, p).scalar());
  }
  float v;
  EXPECT_FALSE(zones.constant_at(Vec3(1.1f, 0, 0), &v));  // on the noisy surface
  EXPECT_FALSE(zones.constant_at(Vec3(5, 0, 0), &v));     // outside the bounds
}

TEST(RegionBounds, ConstantZonesChangeNoBitOfARender) {
  RenderInputs in;
  in.density = pyroclastic_density();
  in.emission = Field(Vec3(0.03f, 0.035f, 0.05f));
  RenderSettings s;
  s.bounds = Domain({-1.6f, -1.6f, -1.6f}, {3.2f, 3.2f, 3.2f}, {0, 0, 0}, {0.02f, 0.02f, 0.02f});
  s.step = 0.02f;
  s.shadows = Shadows::Grid;
  s.shadow_resolution = 24;
  s.shadow_step = 0.04f;
  Light sun;
  sun.direction = normalize(Vec3(-1, -0.8f, -0.6f));
  const Camera cam = Camera::perspective({0, 0.4f, 4.5f}, {0, 0, 0}, {0, 1, 0}, 40, 48, 36);
  RenderStats zoned, plain;
  const Image a = render(cam, in, {sun}, s, &zoned);
  s.skip_empty = false;  // no zones: every sample evaluated
  const Image b = render(cam, in, {sun}, s, &plain);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0);
  EXPECT_GT(zoned.constant_samples, zoned.samples / 20);
  EXPECT_EQ(plain.constant_samples, 0u);
}

}  // namespace
}  // namespace felt
