// Helpers for tests of sparse caches: a sphere with exact bounds, grid options, and
// bit-for-bit comparisons of cells and reads.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "field/field.h"
#include "grid/cache.h"
#include "grid/sampler.h"
#include "test_util.h"

namespace felt::test {

inline const Vec3 kCentre(0.1f, -0.05f, 0.2f);

// A sphere's distance, positive inside: exact bounds (the interval evaluator bounds
// length() tightly), so far bricks are decided once it is clamped.
inline Field sphere(float radius) { return Field(radius) - length(identity() - Field(kCentre)); }

inline GridOptions options(Storage storage, float lowest = -INFINITY, float highest = INFINITY) {
  GridOptions o;
  o.storage = storage;
  o.clamp = {lowest, highest};
  return o;
}

inline bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every cell of two grids over the same domain holds the same bits.
inline void expect_same_cells(const GridData& a, const GridData& b) {
  ASSERT_EQ(a.domain().cells(), b.domain().cells());
  ASSERT_EQ(a.components(), b.components());
  int64_t differ = 0;
  for (int64_t k = 0; k < a.nz(); ++k)
    for (int64_t j = 0; j < a.ny(); ++j)
      for (int64_t i = 0; i < a.nx(); ++i)
        for (int c = 0; c < a.components(); ++c) differ += !same_bits(a.at(i, j, k, c), b.at(i, j, k, c));
  EXPECT_EQ(differ, 0);
}

// Samples both grids at random points (in and beyond the domain) with every interpolation
// and derivative order, and expects the same bits.
inline void expect_same_reads(const GridRef& a, const GridRef& b) {
  const std::vector<Vec3> pts = test::random_points(4000, -1.3f, 1.3f, 17);
  std::vector<float> x, y, z;
  for (const Vec3& p : pts) x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
  for (const Interpolation in : {Interpolation::Linear, Interpolation::Cubic})
    for (int order = 0; order <= 1; ++order) {
      const int n = leaf_output_count(a->components(), order);
      std::vector<std::vector<float>> oa(size_t(n), std::vector<float>(pts.size())), ob = oa;
      std::vector<float*> pa, pb;
      for (int k = 0; k < n; ++k) pa.push_back(oa[size_t(k)].data()), pb.push_back(ob[size_t(k)].data());
      sample_grid(*a, in, order, x.data(), y.data(), z.data(), pts.size(), pa.data());
      sample_grid(*b, in, order, x.data(), y.data(), z.data(), pts.size(), pb.data());
      for (int k = 0; k < n; ++k)
        for (size_t p = 0; p < pts.size(); ++p)
          ASSERT_TRUE(same_bits(oa[size_t(k)][p], ob[size_t(k)][p]))
              << "output " << k << " order " << order << " cubic " << (in == Interpolation::Cubic) << " at " << p;
    }
}

inline const Domain kDomain({-1, -1, -1}, {2, 2, 2}, {0.2f, -0.1f, 0.3f}, {0.02f, 0.02f, 0.02f});  // 100^3, rotated

}  // namespace felt::test
