// FFT noise: zero mean, unit variance, the Gaussian spectrum's correlation, periodicity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "noise/fft_noise.h"
#include "util/error.h"

namespace felt {
namespace {

// Correlation of values `lag` cells apart along x, wrapping around (periodic) or not.
double correlation(const GridData& g, int64_t lag, bool wrap) {
  double s = 0;
  int64_t count = 0;
  for (int64_t k = 0; k < g.nz(); ++k)
    for (int64_t j = 0; j < g.ny(); ++j)
      for (int64_t i = 0; i < g.nx(); ++i) {
        const int64_t i2 = i + lag;
        if (!wrap && i2 >= g.nx()) continue;
        s += double(g.at(i, j, k)) * double(g.at(i2 % g.nx(), j, k));
        ++count;
      }
  return s / double(count);
}

TEST(FftNoise, ZeroMeanUnitVarianceGaussianCorrelationAndPeriodic) {
  const Domain d({0, 0, 0}, {4, 4, 4}, {0, 0, 0}, {0.0625f, 0.0625f, 0.0625f});  // 64^3
  const float l = 0.15f;
  const GridRef g = fft_noise(d, l, 7);
  double mean = 0;
  for (size_t i = 0; i < g->value_count(); ++i) mean += g->data()[i];
  mean /= double(g->value_count());
  EXPECT_NEAR(mean, 0.0, 1e-5);
  EXPECT_NEAR(correlation(*g, 0, true), 1.0, 1e-4);
  // Power spectrum exp(-k^2 l^2) <-> correlation exp(-r^2 / (4 l^2)).
  for (int64_t lag : {1, 2, 4}) {
    const double r = double(lag) * 0.0625;
    EXPECT_NEAR(correlation(*g, lag, true), std::exp(-r * r / (4 * l * l)), 0.05) << lag;
  }
  // Periodic: the plane of pairs (last, first) is statistically like any plane of
  // neighbouring pairs (i, i+1), and unlike pairs half the domain apart.
  auto plane = [&](int64_t a, int64_t b) {
    double s = 0;
    for (int64_t k = 0; k < g->nz(); ++k)
      for (int64_t j = 0; j < g->ny(); ++j) s += double(g->at(a, j, k)) * double(g->at(b, j, k));
    return s / double(g->ny() * g->nz());
  };
  double mu = 0, m2 = 0;
  const int64_t planes = g->nx() - 1;
  for (int64_t i = 0; i < planes; ++i) {
    const double c = plane(i, i + 1);
    mu += c / double(planes);
    m2 += c * c / double(planes);
  }
  const double sigma = std::sqrt(std::max(0.0, m2 - mu * mu));
  EXPECT_LT(std::fabs(plane(g->nx() - 1, 0) - mu), 4 * sigma + 1e-9);
  EXPECT_GT(std::fabs(plane(g->nx() / 2, 0) - mu), 4 * sigma);
  // Deterministic, seeded.
  const GridRef again = fft_noise(d, l, 7), other = fft_noise(d, l, 8);
  EXPECT_EQ(std::memcmp(g->data(), again->data(), g->value_count() * sizeof(float)), 0);
  EXPECT_NE(std::memcmp(g->data(), other->data(), g->value_count() * sizeof(float)), 0);
  EXPECT_THROW(fft_noise(d, 0, 1), Error);
}

}  // namespace
}  // namespace felt
