// fftdivfree: the projection's identities on periodic and closed boxes, rotated too,
// checked against series computed here independently (naive sums in double).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstring>

#include "fluid/fftdivfree.h"
#include "grid/cache.h"
#include "noise/noise_fields.h"
#include "test_util.h"
#include "util/error.h"
#include "util/parallel.h"

namespace felt {
namespace {

using test::kPi;

// Coordinates along a domain's own axes, from its origin, as fields.
std::array<Field, 3> local_coordinates(const Domain& d) {
  const Field rel = identity() - Field(d.origin());
  return {dot(rel, Field(d.rotation() * Vec3(1, 0, 0))), dot(rel, Field(d.rotation() * Vec3(0, 1, 0))),
          dot(rel, Field(d.rotation() * Vec3(0, 0, 1)))};
}

// The world vectorfield whose components along the domain's axes are `local`.
Field from_local(const Domain& d, const Field& lx, const Field& ly, const Field& lz) {
  return lx * Field(d.rotation() * Vec3(1, 0, 0)) + ly * Field(d.rotation() * Vec3(0, 1, 0)) +
         lz * Field(d.rotation() * Vec3(0, 0, 1));
}

Vec3 local_value(const GridData& g, int64_t i, int64_t j, int64_t k) {
  const Vec3 w(g.at(i, j, k, 0), g.at(i, j, k, 1), g.at(i, j, k, 2));
  return w * g.domain().rotation();
}

// max |result - expected| over the cells, relative to max |expected| (or to `scale`).
double relative_difference(const GridData& g, const Field& expected, double scale = 0) {
  test::Probe probe(expected);
  double worst = 0, largest = scale;
  const auto n = g.domain().cells();
  for (int64_t k = 0; k < n[2]; ++k)
    for (int64_t j = 0; j < n[1]; ++j)
      for (int64_t i = 0; i < n[0]; ++i) {
        const Vec3 want = probe.v(g.domain().cell_center(i, j, k));
        for (int c = 0; c < 3; ++c) {
          worst = std::max(worst, std::fabs(double(g.at(i, j, k, c)) - double(want[c])));
          largest = std::max(largest, std::fabs(double(want[c])));
        }
      }
  return worst / std::max(largest, 1e-30);
}

double grid_difference(const GridData& a, const GridData& b, double scale = 0) {
  double worst = 0, largest = scale;
  for (size_t q = 0; q < a.value_count(); ++q) {
    worst = std::max(worst, std::fabs(double(a.data()[q]) - double(b.data()[q])));
    largest = std::max(largest, std::fabs(double(a.data()[q])));
  }
  return worst / std::max(largest, 1e-30);
}

// The divergence of the periodic Fourier series of the samples, by a naive DFT: the
// largest |sum_c i k_c U_c(k)| relative to the largest |k| |U(k)|. The Nyquist wave of
// an axis has derivative 0 (the samples cannot see it).
// The largest divergence of one mode and the largest |k| |U(k)|, whose ratio is the
// relative divergence.
struct Divergence {
  double worst = 0, scale = 0;
  double relative() const { return worst / std::max(scale, 1e-30); }
};

Divergence periodic_divergence(const GridData& g) {
  const Domain& d = g.domain();
  const auto n = d.cells();
  auto wave = [](int64_t s, int64_t cells, double len) {
    if (cells % 2 == 0 && s == cells / 2) return 0.0;
    return 2 * kPi * double(s <= cells / 2 ? s : s - cells) / len;
  };
  double worst = 0, scale = 0;
  for (int64_t kz = 0; kz < n[2]; ++kz)
    for (int64_t ky = 0; ky < n[1]; ++ky)
      for (int64_t kx = 0; kx < n[0]; ++kx) {
        std::complex<double> u[3];
        for (int64_t k = 0; k < n[2]; ++k)
          for (int64_t j = 0; j < n[1]; ++j)
            for (int64_t i = 0; i < n[0]; ++i) {
              const double phase =
                  -2 * kPi *
                  (double(kx * i) / double(n[0]) + double(ky * j) / double(n[1]) + double(kz * k) / double(n[2]));
              const std::complex<double> e(std::cos(phase), std::sin(phase));
              const Vec3 v = local_value(g, i, j, k);
              for (int c = 0; c < 3; ++c) u[c] += double(v[c]) * e;
            }
        const double w[3] = {wave(kx, n[0], d.lengths().x), wave(ky, n[1], d.lengths().y),
                             wave(kz, n[2], d.lengths().z)};
        const std::complex<double> div = w[0] * u[0] + w[1] * u[1] + w[2] * u[2];
        worst = std::max(worst, std::abs(div));
        scale = std::max(scale, std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) *
                                    std::sqrt(std::norm(u[0]) + std::norm(u[1]) + std::norm(u[2])));
      }
  return {worst, scale};
}

// The same for closed walls: component c is a sine series along axis c and a cosine
// series along the others (cell-centred DST-II / DCT-II bases); the divergence of mode
// (m, p, q) is kx a + ky b + kz c with k = pi (m, p, q) / L.
Divergence closed_divergence(const GridData& g) {
  const Domain& d = g.domain();
  const auto n = d.cells();
  auto basis = [&](int axis, int64_t mode, int64_t cell, bool sine) {
    const double t = kPi * double(mode) * (double(cell) + 0.5) / double(n[size_t(axis)]);
    return sine ? std::sin(t) : std::cos(t);
  };
  double worst = 0, scale = 0;
  for (int64_t q = 0; q < n[2]; ++q)
    for (int64_t p = 0; p < n[1]; ++p)
      for (int64_t m = 0; m < n[0]; ++m) {
        const int64_t mode[3] = {m, p, q};
        double coef[3] = {0, 0, 0};
        for (int c = 0; c < 3; ++c) {
          if (mode[c] == 0) continue;  // no sine of index 0: this component has no such mode
          double sum = 0, norm = 0;
          for (int64_t k = 0; k < n[2]; ++k)
            for (int64_t j = 0; j < n[1]; ++j)
              for (int64_t i = 0; i < n[0]; ++i) {
                const double b = basis(0, m, i, c == 0) * basis(1, p, j, c == 1) * basis(2, q, k, c == 2);
                sum += double(local_value(g, i, j, k)[c]) * b;
                norm += b * b;
              }
          coef[c] = sum / norm;
        }
        const double w[3] = {kPi * double(m) / d.lengths().x, kPi * double(p) / d.lengths().y,
                             kPi * double(q) / d.lengths().z};
        worst = std::max(worst, std::fabs(w[0] * coef[0] + w[1] * coef[1] + w[2] * coef[2]));
        scale = std::max(scale, std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]) *
                                    std::sqrt(coef[0] * coef[0] + coef[1] * coef[1] + coef[2] * coef[2]));
      }
  return {worst, scale};
}

const Domain kBox = Domain::with_cells(Vec3(0.3f, -0.2f, 0.1f), Vec3(2, 1.5f, 2.5f), Vec3(0, 0, 0), {8, 6, 10});
const Domain kTilted =
    Domain::with_cells(Vec3(-0.4f, 0.2f, 0.3f), Vec3(1.8f, 2.2f, 1.6f), Vec3(0.3f, -0.5f, 0.7f), {7, 8, 6});

Field periodic_potential(const Domain& d) {
  const auto x = local_coordinates(d);
  const Vec3 L = d.lengths();
  const float a = float(2 * kPi) / L.x, b = float(2 * kPi) / L.y, c = float(2 * kPi) / L.z;
  return sin(Field(a) * x[0] + Field(0.4f)) * cos(Field(2 * b) * x[1]) * sin(Field(c) * x[2] + Field(1.0f)) +
         Field(0.5f) * cos(Field(a) * x[0] + Field(b) * x[1] - Field(c) * x[2]);
}

Field periodic_potential_vector(const Domain& d) {
  const auto x = local_coordinates(d);
  const Vec3 L = d.lengths();
  const float a = float(2 * kPi) / L.x, b = float(2 * kPi) / L.y, c = float(2 * kPi) / L.z;
  return from_local(d, sin(Field(b) * x[1]) * cos(Field(c) * x[2]), cos(Field(2 * a) * x[0] + Field(0.3f)),
                    sin(Field(a) * x[0] + Field(c) * x[2]));
}

// Pressure with zero normal derivative on the walls: cosines of pi m x / L.
Field closed_potential(const Domain& d) {
  const auto x = local_coordinates(d);
  const Vec3 L = d.lengths();
  const float a = float(kPi) / L.x, b = float(kPi) / L.y, c = float(kPi) / L.z;
  return cos(Field(a) * x[0]) * cos(Field(2 * b) * x[1]) * cos(Field(c) * x[2]) +
         Field(0.7f) * cos(Field(3 * a) * x[0]) * cos(Field(c) * x[2]);
}

// Streamfunctions vanishing on the walls they cross, so their curl has no normal flow.
Field closed_potential_vector(const Domain& d) {
  const auto x = local_coordinates(d);
  const Vec3 L = d.lengths();
  const float a = float(kPi) / L.x, b = float(kPi) / L.y, c = float(kPi) / L.z;
  const Field psi_z = sin(Field(a) * x[0]) * sin(Field(b) * x[1]) * cos(Field(c) * x[2]);
  const Field psi_x = cos(Field(2 * a) * x[0]) * sin(Field(b) * x[1]) * sin(Field(c) * x[2]);
  return from_local(d, psi_x, Field(0.0f), psi_z);
}

struct ProjectionCase {
  const char* name;
  const Domain* domain;
  FlowBoundary boundary;
};
void PrintTo(const ProjectionCase& c, std::ostream* os) { *os << c.name; }
class Projection : public ::testing::TestWithParam<ProjectionCase> {};

TEST_P(Projection, GradientProjectsToZero) {
  const ProjectionCase& c = GetParam();
  const Field phi = c.boundary == FlowBoundary::Periodic ? periodic_potential(*c.domain) : closed_potential(*c.domain);
  const Field u = grad(phi);
  const GridRef p = fft_divergence_free(u, *c.domain, c.boundary);
  // Relative to the gradient's own size: what is left is round-off.
  test::Probe probe(u);
  double largest = 0;
  for (const Vec3& x : test::random_points(64, -1, 1)) largest = std::max(largest, double(length(probe.v(x))));
  EXPECT_LT(relative_difference(*p, Field(Vec3(0, 0, 0)), largest), 2e-6) << c.name;
}

TEST_P(Projection, CurlIsKept) {
  const ProjectionCase& c = GetParam();
  const Field a =
      c.boundary == FlowBoundary::Periodic ? periodic_potential_vector(*c.domain) : closed_potential_vector(*c.domain);
  const Field u = curl(a);
  EXPECT_LT(relative_difference(*fft_divergence_free(u, *c.domain, c.boundary), u), 2e-6) << c.name;
}

TEST_P(Projection, IsIdempotentAndDivergenceFree) {
  const ProjectionCase& c = GetParam();
  const Field u =
      noisy_velocity(perlin(3), Vec3(0.37f, 1.73f, 2.11f), Vec3(4.19f, 3.07f, 5.71f)) + Field(Vec3(0.2f, -0.1f, 0.3f));
  const GridRef once = fft_divergence_free(u, *c.domain, c.boundary);
  const GridRef twice = fft_divergence_free(grid_field(once), *c.domain, c.boundary);
  EXPECT_LT(grid_difference(*once, *twice), 3e-6) << c.name;
  const double div =
      (c.boundary == FlowBoundary::Periodic ? periodic_divergence(*once) : closed_divergence(*once)).relative();
  EXPECT_LT(div, 2e-6) << c.name;
  // And the input was far from divergence-free, so the projection did something.
  const GridRef sampled = sample_to_grid(u, *c.domain);
  const double before =
      (c.boundary == FlowBoundary::Periodic ? periodic_divergence(*sampled) : closed_divergence(*sampled)).relative();
  EXPECT_GT(before, 0.05) << c.name;
}

INSTANTIATE_TEST_SUITE_P(Boxes, Projection,
                         ::testing::Values(ProjectionCase{"periodic", &kBox, FlowBoundary::Periodic},
                                           ProjectionCase{"closed", &kBox, FlowBoundary::Closed},
                                           ProjectionCase{"periodic rotated", &kTilted, FlowBoundary::Periodic},
                                           ProjectionCase{"closed rotated", &kTilted, FlowBoundary::Closed}),
                         [](const auto& test_info) {
                           std::string s = test_info.param.name;
                           for (char& ch : s)
                             if (ch == ' ') ch = '_';
                           return s;
                         });

TEST(FftDivFree, PeriodicKeepsTheMeanFlow) {
  const Field u(Vec3(0.5f, -1.0f, 2.0f));
  EXPECT_LT(relative_difference(*fft_divergence_free(u, kBox, FlowBoundary::Periodic), u), 1e-6);
}

// No flux through closed walls: the flow through every cross-section of the box
// (the sum of the normal component over a layer of cells) vanishes, since what enters
// through one face of the slab between the wall and the layer must leave through the
// other; for any velocity, on both kinds of box.
TEST(FftDivFree, ClosedWallsHaveNoFluxThroughAnyCrossSection) {
  for (const Domain* d : {&kBox, &kTilted})
    for (const Field& u :
         {Field(Vec3(1, 0.5f, -2)), noisy_velocity(perlin(2), Vec3(0.37f, 1.73f, 2.11f), Vec3(4.19f, 3.07f, 5.71f))}) {
      const GridRef p = fft_divergence_free(u, *d, FlowBoundary::Closed);
      const auto n = d->cells();
      for (int axis = 0; axis < 3; ++axis)
        for (int64_t layer = 0; layer < n[size_t(axis)]; ++layer) {
          double flux = 0, cells = 0;
          for (int64_t k = 0; k < n[2]; ++k)
            for (int64_t j = 0; j < n[1]; ++j)
              for (int64_t i = 0; i < n[0]; ++i) {
                const int64_t at[3] = {i, j, k};
                if (at[axis] != layer) continue;
                const double v = local_value(*p, i, j, k)[axis];
                flux += v;
                cells += 1;
              }
          // Round-off of velocities of size about 1 (an unprojected layer carries ~cells).
          EXPECT_LT(std::fabs(flux), 2e-6 * cells) << "axis " << axis << " layer " << layer;
        }
    }
}

TEST(FftDivFree, SameBitsOnAnyThreadCount) {
  const Field u = noisy_velocity(perlin(5), Vec3(0.37f, 1.73f, 2.11f), Vec3(4.19f, 3.07f, 5.71f));
  const Domain d = Domain::with_cells(Vec3(-1, -1, -1), Vec3(2, 2, 2), Vec3(0.1f, 0.2f, 0.3f), {24, 20, 18});
  for (FlowBoundary b : {FlowBoundary::Periodic, FlowBoundary::Closed}) {
    set_thread_count(1);
    const GridRef one = fft_divergence_free(u, d, b);
    set_thread_count(3);
    const GridRef three = fft_divergence_free(u, d, b);
    set_thread_count(0);
    const GridRef all = fft_divergence_free(u, d, b);
    ASSERT_EQ(one->value_count(), three->value_count());
    EXPECT_EQ(0, std::memcmp(one->data(), three->data(), one->value_count() * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(one->data(), all->data(), one->value_count() * sizeof(float)));
  }
}

TEST(FftDivFree, NotFiniteVelocityIsAnError) {
  const Field u = make_vector(sqrt(component(identity(), 0)), Field(0.0f), Field(0.0f));  // NaN where x < 0
  try {
    fft_divergence_free(u, Domain::with_cells(Vec3(-1, 0, 0), Vec3(2, 1, 1), Vec3(0, 0, 0), {4, 4, 4}),
                        FlowBoundary::Periodic);
    FAIL() << "no error";
  } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find("not finite at ("), std::string::npos) << e.what(); }
}

TEST(FftDivFree, OddAndTinyShapes) {
  // One cell along an axis, odd counts: still a projection. (Along a single-cell axis a
  // closed box allows no flow, so 9x1x1 projects to zero: errors are relative to the
  // input's size.)
  for (const auto& cells :
       {std::array<int64_t, 3>{1, 5, 7}, std::array<int64_t, 3>{9, 1, 1}, std::array<int64_t, 3>{3, 3, 3}})
    for (FlowBoundary b : {FlowBoundary::Periodic, FlowBoundary::Closed}) {
      const Domain d = Domain::with_cells(Vec3(0, 0, 0), Vec3(1, 1.3f, 0.7f), Vec3(0, 0, 0), cells);
      const Field u = noisy_velocity(perlin(1), Vec3(0.37f, 1.73f, 2.11f), Vec3(4.19f, 3.07f, 5.71f));
      const GridRef sampled = sample_to_grid(u, d);
      double size = 0;
      for (size_t q = 0; q < sampled->value_count(); ++q) size = std::max(size, double(std::fabs(sampled->data()[q])));
      const GridRef once = fft_divergence_free(u, d, b);
      const std::string what = std::to_string(cells[0]) + "x" + std::to_string(cells[1]) + "x" +
                               std::to_string(cells[2]) + (b == FlowBoundary::Periodic ? " periodic" : " closed");
      EXPECT_LT(grid_difference(*once, *fft_divergence_free(grid_field(once), d, b), size), 3e-6) << what;
      auto divergence = [&](const GridData& g) {
        return b == FlowBoundary::Periodic ? periodic_divergence(g) : closed_divergence(g);
      };
      EXPECT_LT(divergence(*once).worst / divergence(*sampled).scale, 2e-6) << what;
    }
}

}  // namespace
}  // namespace felt
