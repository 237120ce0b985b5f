// math/: vectors, matrices, rotations, domains, hashing, intervals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "math/domain.h"
#include "math/hash_rng.h"
#include "math/interval.h"
#include "math/rotation.h"
#include "test_util.h"
#include "util/error.h"

namespace felt {
namespace {

Mat3 sample_matrix() { return Mat3::from_rows({2, -1, 0.5f}, {0.3f, 1.5f, -2}, {1, 0.25f, 3}); }

TEST(Mat3, InverseTimesMatrixIsIdentity) {
  const Mat3 a = sample_matrix();
  const Mat3 p = a * a.inverse();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(p.m[i][j], i == j ? 1.0f : 0.0f, 1e-6f);
}

TEST(Mat3, DeterminantIsMultiplicativeAndTransposeInvariant) {
  const Mat3 a = sample_matrix(), b = Mat3::from_rows({1, 2, 3}, {0, 1, 4}, {5, 6, 0});
  EXPECT_NEAR((a * b).det(), a.det() * b.det(), 1e-4f * std::fabs(a.det() * b.det()));
  EXPECT_FLOAT_EQ(a.transposed().det(), a.det());
  EXPECT_FLOAT_EQ(b.det(), 1.0f);  // the classic example: det = 1
}

TEST(Mat3, OuterProductAndProducts) {
  const Vec3 u(1, 2, 3), v(-1, 0.5f, 2);
  const Mat3 o = outer(u, v);
  EXPECT_FLOAT_EQ(o.m[1][2], 4.0f);
  // (u v^T) w = u (v . w)
  const Vec3 w(0.3f, -2, 1);
  const Vec3 lhs = o * w, rhs = u * dot(v, w);
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(lhs[i], rhs[i]);
  // w^T M = M^T w
  const Mat3 a = sample_matrix();
  const Vec3 l = w * a, r = a.transposed() * w;
  for (int i = 0; i < 3; ++i) EXPECT_FLOAT_EQ(l[i], r[i]);
  EXPECT_FLOAT_EQ(a.trace(), 6.5f);
}

TEST(Rotation, MatrixIsOrthonormalWithUnitDeterminant) {
  const Mat3 r = rotation_matrix({0.3f, -1.1f, 0.7f});
  const Mat3 rtr = r.transposed() * r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(rtr.m[i][j], i == j ? 1.0f : 0.0f, 1e-6f);
  EXPECT_NEAR(r.det(), 1.0f, 1e-6f);
}

TEST(Rotation, QuarterTurnAboutZMapsXToY) {
  const Mat3 r = rotation_matrix({0, 0, float(M_PI / 2)});
  const Vec3 y = r * Vec3(1, 0, 0);
  EXPECT_NEAR(y.x, 0, 1e-7f);
  EXPECT_NEAR(y.y, 1, 1e-7f);
  EXPECT_NEAR(y.z, 0, 1e-7f);
}

TEST(Rotation, VectorRoundTripsIncludingNearPi) {
  const Vec3 cases[] = {{0, 0, 0},           {1e-8f, 0, 0},
                        {0.3f, -1.1f, 0.7f}, {0, 0, 3.1415f},
                        {2.2f, 0.1f, -1.9f}, {float(M_PI) * 0.577f, float(M_PI) * 0.577f, float(M_PI) * 0.577f}};
  for (const Vec3& rv : cases) {
    const Vec3 back = rotation_vector(rotation_matrix(rv));
    const Mat3 a = rotation_matrix(rv), b = rotation_matrix(back);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(a.m[i][j], b.m[i][j], 2e-5f) << rv.x << " " << rv.y << " " << rv.z;
  }
}

TEST(Domain, CellCountsAndCentres) {
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  EXPECT_EQ(d.cells()[0], 20);
  EXPECT_EQ(d.cell_count(), 8000);
  const Vec3 c = d.cell_center(0, 0, 0);
  EXPECT_NEAR(c.x, -0.95f, 1e-6f);
  const Vec3 idx = d.to_index(c);
  EXPECT_NEAR(idx.x, 0, 1e-5f);
  EXPECT_NEAR(idx.y, 0, 1e-5f);
}

TEST(Domain, RotatedDomainMapsAxesAndRoundTrips) {
  // A quarter turn about z: the domain's x axis points along world y.
  const Domain d({1, 2, 3}, {4, 2, 1}, {0, 0, float(M_PI / 2)}, {0.5f, 0.5f, 0.5f});
  const Vec3 end = d.to_world({4, 0, 0});
  EXPECT_NEAR(end.x, 1, 1e-5f);
  EXPECT_NEAR(end.y, 6, 1e-5f);
  EXPECT_TRUE(d.contains({0.5f, 4, 3.5f}));   // local (2, 0.5, 0.5)
  EXPECT_FALSE(d.contains({1.5f, 4, 3.5f}));  // local y = -0.5
  for (const Vec3& p : test::random_points(50, -5, 5)) {
    const Vec3 q = d.index_to_world(d.to_index(p));
    EXPECT_NEAR(q.x, p.x, 1e-5f);
    EXPECT_NEAR(q.y, p.y, 1e-5f);
    EXPECT_NEAR(q.z, p.z, 1e-5f);
    const Domain::Affine a = d.world_to_index();
    const Vec3 i1 = a.a * p + a.b, i2 = d.to_index(p);
    EXPECT_NEAR(i1.x, i2.x, 1e-5f);
    EXPECT_NEAR(i1.z, i2.z, 1e-5f);
  }
}

// Rows of centres (cachewrite's) are cell_center's bits, not a running sum of steps
// (which drifts by roundings along a row of thousands of cells).
TEST(Domain, RowsOfCellCentresAreCellCentersBits) {
  const Domain d({-3.1f, 2.2f, 0.7f}, {40, 3, 2}, {0.3f, -0.7f, 1.1f}, {0.01f, 0.05f, 0.1f});
  std::vector<float> x(4000), y(4000), z(4000);
  d.cell_centres(0, 4000, 17, 13, x.data(), y.data(), z.data());
  for (int64_t i = 0; i < 4000; ++i) {
    const Vec3 p = d.cell_center(i, 17, 13);
    ASSERT_EQ(
        std::memcmp(&p.x, &x[size_t(i)], 4) | std::memcmp(&p.y, &y[size_t(i)], 4) | std::memcmp(&p.z, &z[size_t(i)], 4),
        0)
        << "cell " << i;
    // And cell_center is the documented map: origin + R ((i, j, k) + 1/2) h, in double.
    const Vec3 l{float((i + 0.5) * d.cell_size().x), float(17.5 * d.cell_size().y), float(13.5 * d.cell_size().z)};
    const Vec3 w = d.origin() + d.rotation() * l;
    EXPECT_NEAR(p.x, w.x, 1e-5f);
    EXPECT_NEAR(p.y, w.y, 1e-5f);
    EXPECT_NEAR(p.z, w.z, 1e-5f);
  }
}

TEST(Domain, CellSizeAdjustsToTileTheBox) {
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.3f, 0.3f, 0.3f});
  EXPECT_EQ(d.cells()[0], 3);
  EXPECT_NEAR(d.cell_size().x, 1.0f / 3, 1e-7f);
}

TEST(Domain, RejectsBadParameters) {
  EXPECT_THROW(Domain({0, 0, 0}, {1, -1, 1}, {0, 0, 0}, {0.1f, 0.1f, 0.1f}), Error);
  EXPECT_THROW(Domain({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0, 0.1f, 0.1f}), Error);
  EXPECT_THROW(Domain({NAN, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.1f, 0.1f, 0.1f}), Error);
  EXPECT_THROW(Domain({0, 0, 0}, {1e9f, 1, 1}, {0, 0, 0}, {1e-3f, 1, 1}), Error);
}

TEST(HashRng, DeterministicAndWellSpread) {
  EXPECT_EQ(hash32(7, 1, 2, 3), hash32(7, 1, 2, 3));
  EXPECT_NE(hash32(7, 1, 2, 3), hash32(7, 1, 2, 4));
  EXPECT_NE(hash32(7, 1, 2, 3), hash32(8, 1, 2, 3));
  // Mean and variance of unit_float over many counters match U(0,1).
  double sum = 0, sum2 = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = unit_float(hash32(42, uint32_t(i)));
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12, 0.002);
}

TEST(Interval, ContainsEveryPointwiseResult) {
  const auto pts = test::random_points(200, -3, 3, 9);
  for (size_t i = 0; i + 1 < pts.size(); i += 2) {
    const Interval a(std::min(pts[i].x, pts[i].y), std::max(pts[i].x, pts[i].y));
    const Interval b(std::min(pts[i + 1].x, pts[i + 1].y), std::max(pts[i + 1].x, pts[i + 1].y));
    for (float s : {0.0f, 0.3f, 1.0f}) {
      const float x = std::min(a.hi, a.lo + s * a.width()), y = std::min(b.hi, b.lo + (1 - s) * b.width());
      EXPECT_TRUE((a + b).contains(x + y));
      EXPECT_TRUE((a - b).contains(x - y));
      EXPECT_TRUE((a * b).contains(x * y));
      EXPECT_TRUE(abs(a).contains(std::fabs(x)));
      EXPECT_TRUE(square(a).contains(x * x));
      if (!b.contains(0)) { EXPECT_TRUE((a / b).contains(x / y)); }
    }
  }
  EXPECT_TRUE((Interval(1, 2) / Interval(-1, 1)).contains(1e30f));
}

}  // namespace
}  // namespace felt
