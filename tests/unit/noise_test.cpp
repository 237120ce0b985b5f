// noise/: Perlin's improved noise, its derivatives, Worley, fractal sums.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "field/eval_interval.h"
#include "field/evaluate.h"
#include "noise/noise_fields.h"
#include "noise/perlin.h"
#include "noise/worley.h"
#include "test_util.h"
#include "util/cpu.h"
#include "util/error.h"

namespace felt {
namespace {

using test::Probe;

TEST(Perlin, MatchesPerlinsReferenceImplementation) {
  // Ken Perlin's Java ImprovedNoise.noise(3.14, 42, 7), computed in double there.
  EXPECT_NEAR(perlin_noise(perlin_reference_permutation(), 3.14f, 42.0f, 7.0f), 0.136919958784, 2e-6);
}

TEST(Perlin, ZeroAtEveryLatticePoint) {
  for (int i = -5; i <= 5; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k : {-7, 0, 2, 300}) {
        float out[10];
        perlin_noise(perlin_reference_permutation(), float(i), float(j), float(k), 2, out);
        EXPECT_EQ(out[0], 0.0f);
      }
}

TEST(Perlin, BoundedAndContinuous) {
  Probe n(perlin(7));
  float lo = 0, hi = 0;
  for (const Vec3& p : test::random_points(200000, -50, 50, 11)) {
    const float v = n.s(p);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    // Continuity: a tiny step changes the value by at most |grad| * step, |grad| <= ~3.
    const float w = n.s(p + Vec3(1e-3f, -1e-3f, 1e-3f));
    ASSERT_LE(std::fabs(w - v), 6e-3f);
  }
  EXPECT_GE(lo, NoiseSource::get(NoiseKind::Perlin, 7)->lower_bound());
  EXPECT_LE(hi, NoiseSource::get(NoiseKind::Perlin, 7)->upper_bound());
  EXPECT_LT(lo, -0.6f);  // and it does use its range
  EXPECT_GT(hi, 0.6f);
}

TEST(Noise, NeverNaNSoUnboundedBoxesHaveFiniteBounds) {
  // A position that is not finite gives 0 (the derivatives too).
  const auto& p = perlin_reference_permutation();
  EXPECT_EQ(perlin_noise(p, INFINITY, 0.5f, 0.25f), 0.0f);
  EXPECT_EQ(perlin_noise(p, NAN, 0.5f, 0.25f), 0.0f);
  float w[4];
  worley_noise(7, 0.5f, -INFINITY, NAN, 1, w);
  EXPECT_EQ(w[0], 0.0f);
  // So bounds over all space (upperbound(f) of scripts, the cloud library's reach) are
  // the noise's range, not "may be NaN", through any scaling of the position, and so is
  // the bound over a position that may be NaN (log of x over [-1, 1]).
  const Field maybe_nan_position = make_vector(log(component(identity(), 0)), 0.0f, 0.0f);
  for (const Field& f : {perlin(7), compose(perlin(7), identity() * Field(8.0f)), Field(0.05f) * abs(perlin(3)),
                         worley(2), compose(perlin(7), maybe_nan_position)}) {
    const Tape tape = compile({f});
    IntervalEvaluator iv(tape);
    Bound b;
    iv.eval(Interval(-INFINITY, INFINITY), Interval(-INFINITY, INFINITY), Interval(-INFINITY, INFINITY), &b);
    EXPECT_FALSE(b.nan);
    EXPECT_GE(b.v.lo, -1.05f);
    EXPECT_LE(b.v.hi, 1.7321f);
  }
}

// The batch kernels (sixteen lanes with AVX-512F, eight with AVX2) give the scalar bits at every
// point: ordinary, negative, near and on lattice points, huge, non-finite, and at every
// length (lanes past a multiple of eight take the scalar path).
TEST(Perlin, BatchKernelGivesTheScalarBitsLaneByLane) {
  for (uint32_t seed : {0u, 7u}) {
    const auto source = NoiseSource::get(NoiseKind::Perlin, seed);
    const auto& perm = source->permutation();
    const std::array<int32_t, 512> wide = perlin_pairs(perm);
    std::vector<float> x, y, z;
    for (const Vec3& p : test::random_points(5000, -300, 300, 17 + seed))
      x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
    const float special[] = {0.0f, -0.0f,  1.0f,  -1.0f,    255.0f,    256.0f, 1e-30f,      0.99999994f,
                             3e9f, -3e38f, 1e30f, INFINITY, -INFINITY, NAN,    16777216.0f, -2.5f};
    for (float a : special)
      for (float b : special) x.push_back(a), y.push_back(b), z.push_back(0.5f);
    // Every instruction set this CPU has (sixteen lanes, eight, none), at lengths that
    // leave every kind of tail.
    for (const Simd simd : {Simd::Avx512, Simd::Avx2, Simd::Scalar}) {
      set_simd_limit(simd);
      for (size_t n : {x.size(), size_t(7), size_t(8), size_t(9), size_t(1), size_t(16), size_t(23), size_t(31)}) {
        std::vector<float> batch(n);
        perlin_noise_batch(perm, wide, x.data(), y.data(), z.data(), n, batch.data());
        for (size_t i = 0; i < n; ++i) {
          const float one = perlin_noise(perm, x[i], y[i], z[i]);
          ASSERT_EQ(std::memcmp(&one, &batch[i], sizeof(float)), 0)
              << x[i] << " " << y[i] << " " << z[i] << " (limit " << int(simd) << ")";
        }
      }
    }
    set_simd_limit(Simd::Avx512);
    // The leaf's batches with derivatives (values at SIMD width, derivatives point by
    // point) against the scalar kernel's every output.
    for (const int order : {1, 2}) {
      const int k = leaf_output_count(1, order);
      std::vector<std::vector<float>> outs(size_t(k), std::vector<float>(x.size()));
      std::vector<float*> o;
      for (auto& v : outs) o.push_back(v.data());
      source->eval(order, x.data(), y.data(), z.data(), x.size(), o.data());
      for (size_t i = 0; i < x.size(); ++i) {
        float one[10];
        perlin_noise(perm, x[i], y[i], z[i], order, one);
        for (int s = 0; s < k; ++s)
          ASSERT_EQ(std::memcmp(&one[s], &outs[size_t(s)][i], sizeof(float)), 0)
              << "order " << order << " output " << s << " at " << x[i] << " " << y[i] << " " << z[i];
      }
    }
  }
}

TEST(Perlin, SeedsGiveDifferentNoiseAndSeedZeroIsTheReference) {
  Probe a(perlin(0)), b(perlin(1));
  EXPECT_EQ(a.s({3.14f, 42, 7}), perlin_noise(perlin_reference_permutation(), 3.14f, 42, 7));
  int differ = 0;
  for (const Vec3& p : test::random_points(100, -10, 10)) differ += a.s(p) != b.s(p);
  EXPECT_GT(differ, 95);
}

TEST(Perlin, DerivativesMatchFiniteDifferences) {
  const auto& perm = perlin_reference_permutation();
  for (const Vec3& p : test::random_points(300, -20, 20, 12)) {
    float o[10];
    perlin_noise(perm, p.x, p.y, p.z, 2, o);
    const double h = 1e-3;
    for (int a = 0; a < 3; ++a) {
      float up[10], dn[10];
      Vec3 q = p, r = p;
      q[a] += float(h);
      r[a] -= float(h);
      perlin_noise(perm, q.x, q.y, q.z, 1, up);
      perlin_noise(perm, r.x, r.y, r.z, 1, dn);
      EXPECT_NEAR(o[1 + a], (up[0] - dn[0]) / (2 * h), 2e-2);
      // Hessian row a from differences of the exact gradient.
      const int slots[3][3] = {{4, 5, 6}, {5, 7, 8}, {6, 8, 9}};
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(o[slots[a][b]], (up[1 + b] - dn[1 + b]) / (2 * h), 5e-2);
    }
  }
}

TEST(Worley, IsTheExactDistanceToTheNearestFeaturePoint) {
  // Against a brute-force search over a 7x7x7 neighbourhood of cells.
  for (const Vec3& p : test::random_points(300, -10, 10, 13)) {
    float out[4];
    worley_noise(3, p.x, p.y, p.z, 1, out);
    const int cx = int(std::floor(p.x)), cy = int(std::floor(p.y)), cz = int(std::floor(p.z));
    double best = 1e9;
    for (int dz = -3; dz <= 3; ++dz)
      for (int dy = -3; dy <= 3; ++dy)
        for (int dx = -3; dx <= 3; ++dx) {
          const uint32_t h = hash32(3, uint32_t(cx + dx), uint32_t(cy + dy), uint32_t(cz + dz));
          const double fx = double(cx + dx) + unit_float(mix32(h ^ 1u));
          const double fy = double(cy + dy) + unit_float(mix32(h ^ 2u));
          const double fz = double(cz + dz) + unit_float(mix32(h ^ 3u));
          best = std::min(best, std::sqrt((p.x - fx) * (p.x - fx) + (p.y - fy) * (p.y - fy) + (p.z - fz) * (p.z - fz)));
        }
    EXPECT_NEAR(out[0], best, 2e-5);
    EXPECT_NEAR(out[1] * out[1] + out[2] * out[2] + out[3] * out[3], 1.0, 1e-5);  // |grad| = 1
  }
}

// The eight-lane search (noise/worley_batch.cpp) against the scalar one, point by
// point, values and gradients: ordinary, negative, on cell faces, at the 1e7 limit and
// beyond, non-finite, on a feature point, and at lengths that leave every tail.
TEST(Worley, BatchKernelGivesTheScalarBitsLaneByLane) {
  for (uint32_t seed : {0u, 3u}) {
    const auto source = NoiseSource::get(NoiseKind::Worley, seed);
    std::vector<float> x, y, z;
    for (const Vec3& p : test::random_points(3000, -300, 300, 19 + seed))
      x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
    for (const Vec3& p : test::random_points(1000, -2, 2, 23)) x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
    const float special[] = {0.0f,  -0.0f,        1.0f, -1.0f,    0.99999994f, -1e-30f, 1e7f,
                             -1e7f, 1.0000001e7f, 3e9f, INFINITY, -INFINITY,   NAN,     2.5f};
    for (float a : special)
      for (float b : special) x.push_back(a), y.push_back(b), z.push_back(0.5f);
    // The feature point of cell (0, 0, 0) itself: a distance of 0.
    const uint32_t h = hash32(seed, 0u, 0u, 0u);
    x.push_back(unit_float(mix32(h ^ 1u))), y.push_back(unit_float(mix32(h ^ 2u))),
        z.push_back(unit_float(mix32(h ^ 3u)));
    for (const Simd simd : {Simd::Avx2, Simd::Scalar}) {
      set_simd_limit(simd);
      for (const int order : {0, 1, 2}) {
        const int k = leaf_output_count(1, order);
        for (size_t n : {x.size(), size_t(7), size_t(8), size_t(9), size_t(23)}) {
          std::vector<std::vector<float>> outs(static_cast<size_t>(k), std::vector<float>(n));
          std::vector<float*> o;
          for (auto& v : outs) o.push_back(v.data());
          source->eval(order, x.data(), y.data(), z.data(), n, o.data());
          for (size_t i = 0; i < n; ++i) {
            float one[10];
            worley_noise(seed, x[i], y[i], z[i], order, one);
            for (int s = 0; s < k; ++s)
              ASSERT_EQ(std::memcmp(&one[s], &outs[size_t(s)][i], sizeof(float)), 0)
                  << "order " << order << " output " << s << " at " << x[i] << " " << y[i] << " " << z[i] << ": "
                  << outs[size_t(s)][i] << " in a batch, " << one[s] << " alone (limit " << int(simd) << ")";
          }
        }
      }
    }
    set_simd_limit(Simd::Avx512);
  }
  float at_feature[4];
  const uint32_t h = hash32(3, 0u, 0u, 0u);
  worley_noise(3, unit_float(mix32(h ^ 1u)), unit_float(mix32(h ^ 2u)), unit_float(mix32(h ^ 3u)), 1, at_feature);
  EXPECT_EQ(at_feature[0], 0.0f);  // the case is exercised
}

TEST(FractalSum, EqualsEquation3_6TermByTerm) {
  const float f = 1.7f, fjump = 2.2f, r = 0.6f;
  Probe fs(fractal_sum(perlin(4), 4, f, fjump, r));
  Probe fs_frac(fractal_sum(perlin(4), 2.25f, f, fjump, r));
  const auto& perm = NoiseSource::get(NoiseKind::Perlin, 4)->permutation();
  for (const Vec3& p : test::random_points(100, -3, 3, 14)) {
    double sum = 0, frac = 0;
    float freq = f, amp = 1;
    for (int i = 0; i < 4; ++i) {
      const float term = amp * perlin_noise(perm, p.x * freq, p.y * freq, p.z * freq);
      sum += term;
      if (i < 2) frac += term;
      if (i == 2) frac += 0.25 * term;
      freq *= fjump;
      amp *= r;
    }
    EXPECT_NEAR(fs.s(p), sum, 1e-5);
    EXPECT_NEAR(fs_frac.s(p), frac, 1e-5);
  }
  EXPECT_THROW(fractal_sum(perlin(), -1, 1, 2, 0.5f), Error);
}

TEST(NoisyVelocity, IsThreeOffsetSamplesEq3_9) {
  const Vec3 d1(0.3f, 0.1f, -0.2f), d2(1.1f, -0.7f, 0.4f);
  Probe u(noisy_velocity(perlin(), d1, d2)), n(perlin());
  for (const Vec3& p : test::random_points(50, -4, 4, 15)) {
    const Vec3 v = u.v(p);
    EXPECT_EQ(v.x, n.s(p));
    EXPECT_EQ(v.y, n.s(p + d1));
    EXPECT_EQ(v.z, n.s(p + d2));
  }
}

}  // namespace
}  // namespace felt
