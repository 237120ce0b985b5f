// The notes' FELT fragments (tests/notes/*.felt) run as written, and their probed
// values match independent C++ computations of the same formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "grid/cache.h"
#include "grid/sampler.h"
#include "lang/driver.h"
#include "noise/noise_fields.h"
#include "noise/perlin.h"
#include "test_paths.h"

namespace felt {
namespace {

// Runs a notes script and returns its printed lines.
std::vector<std::string> run_notes(const std::string& name) {
  const std::string path = std::string(FELT_NOTES_DIR) + "/" + name;
  std::ifstream f(path);
  std::stringstream text;
  text << f.rdbuf();
  std::ostringstream out, err;
  const int rc = lang::run_script_text(name, text.str(), {}, out, err);
  EXPECT_EQ(rc, 0) << err.str();
  EXPECT_EQ(err.str().find("error"), std::string::npos) << err.str();
  std::vector<std::string> lines;
  std::stringstream s(out.str());
  for (std::string l; std::getline(s, l);) lines.push_back(l);
  return lines;
}

// Numbers in a printed line, in order: "(1, 2, 3) 4" -> {1, 2, 3, 4}.
std::vector<double> numbers(const std::string& line) {
  std::vector<double> v;
  std::string clean = line;
  for (char& c : clean)
    if (c == '(' || c == ')' || c == ',') c = ' ';
  std::stringstream s(clean);
  for (std::string tok; s >> tok;) v.push_back(std::strtod(tok.c_str(), nullptr));
  return v;
}

double perlin_ref(double x, double y, double z) {
  return perlin_noise(perlin_reference_permutation(), float(x), float(y), float(z));
}

TEST(NotesScripts, CumuloOnASphereIsThePyroclasticSphere) {
  const auto out = run_notes("cumulo_sphere.felt");
  ASSERT_EQ(out.size(), 3u);
  const double pts[3][3] = {{0.3, 0.5, 0.7}, {-0.9, 0.2, 0.1}, {0.05, -1.2, 0.4}};
  for (int k = 0; k < 3; ++k) {
    const double* p = pts[k];
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    // Eq. 3.3 lands on the sphere x_l = R x / |x| (R = 1); eq. 3.4 adds |N(x_l)|.
    double fs = 0, f = 2, amp = 1;
    for (int i = 0; i < 3; ++i, f *= 2, amp *= 0.5) fs += amp * perlin_ref(p[0] / r * f, p[1] / r * f, p[2] / r * f);
    const double want = 1 - r + std::fabs(0.3 * fs);
    EXPECT_NEAR(numbers(out[size_t(k)])[0], want, 2e-5) << k;
  }
}

TEST(NotesScripts, NoiseLayersFollowEquation3_7AndGriddedCumuloAgrees) {
  const auto out = run_notes("noise_layers.felt");
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0], "2");
  // layer i = noise(x freq fjump^i) rough^i scale, freq 1.5, fjump 2, rough 0.5, scale 0.25
  EXPECT_NEAR(numbers(out[1])[0], 0.25 * perlin_ref(0.45, 0.75, 1.05), 1e-6);
  EXPECT_NEAR(numbers(out[2])[0], 0.25 * 0.5 * perlin_ref(0.9, 1.5, 2.1), 1e-6);
  EXPECT_EQ(out[3], "true");
}

TEST(NotesScripts, NacelleStepMatchesEquations4_7To4_10) {
  const auto out = run_notes("nacelle.felt");
  ASSERT_EQ(out.size(), 2u);
  const double pts[2][3] = {{0.3, 0.2, 0.1}, {-0.5, 0.4, 0.3}};
  const double inv[3] = {1.0, 1 / 0.49, 1 / 0.25};
  for (int k = 0; k < 2; ++k) {
    const double* x = pts[k];
    const double lr = 1 - (x[0] * x[0] * inv[0] + x[1] * x[1] * inv[1] + x[2] * x[2] * inv[2]);
    const double lo = 0.8 - std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    double b[3], bb = 0, bmb = 0;
    for (int i = 0; i < 3; ++i) {
      b[i] = -2 * x[i] * inv[i];
      bb += b[i] * b[i];
      bmb += b[i] * (-2 * inv[i]) * b[i];  // M is the constant diagonal Hessian
    }
    const double del = (lo - lr) / bb, gamma = bmb / bb;
    const double a = (-1 + std::sqrt(1 + 2 * del * gamma)) / gamma;
    const auto got = numbers(out[size_t(k)]);
    ASSERT_EQ(got.size(), 3u);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[size_t(i)], x[i] + a * b[i], 2e-6) << k << " " << i;
  }
}

TEST(NotesScripts, CachedNacelleAgreesWithinInterpolationError) {
  const auto exact = run_notes("nacelle.felt"), cached = run_notes("nacelle_cached.felt");
  ASSERT_EQ(cached.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const auto a = numbers(exact[k]), b = numbers(cached[k]);
    ASSERT_EQ(b.size(), 3u);
    for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], 2e-3) << k << " " << i;
  }
}

TEST(NotesScripts, KnifeCutSeparatesTheTwoSides) {
  const auto out = run_notes("knife.felt");
  ASSERT_EQ(out.size(), 4u);
  auto l0 = [](double x, double y) { return 1 - std::sqrt(x * x + y * y); };
  EXPECT_NEAR(numbers(out[0])[0], 0.5 - 0.2, 1e-6);
  const double in = l0(0.5, 0.1);
  EXPECT_NEAR(numbers(out[1])[0], 0.3 * in, 1e-6);
  EXPECT_NEAR(numbers(out[1])[1], -0.3 * in, 1e-6);
  EXPECT_NEAR(numbers(out[2])[0], -0.7 * l0(-0.5, 0.1), 1e-6);
  EXPECT_NEAR(numbers(out[2])[1], 0.7 * l0(-0.5, 0.1), 1e-6);
  EXPECT_NEAR(numbers(out[3])[0], -0.5, 1e-6);  // outside: the level set itself
  EXPECT_NEAR(numbers(out[3])[1], -0.5, 1e-6);
}

TEST(NotesScripts, KnifePiecesAreTheTwoSphericalCaps) {
  // The notes' lines as written, ls2shape with one argument included.
  const auto out = run_notes("knife_shapes.felt");
  ASSERT_EQ(out.size(), 2u);
  // A plane at x = 0.2 cuts the unit sphere into caps of height 0.8 and 1.2:
  // V = pi h^2 (3 - h) / 3.
  auto cap = [](double h) { return 3.14159265358979 * h * h * (3 - h) / 3; };
  EXPECT_NEAR(numbers(out[0])[0], cap(0.8), 0.03 * cap(0.8));
  EXPECT_NEAR(numbers(out[1])[0], cap(1.2), 0.03 * cap(1.2));
}

TEST(NotesScripts, BoundaryReflectionEquation6_6) {
  const auto out = run_notes("reflect.felt");
  ASSERT_EQ(out.size(), 3u);
  const double pts[3][3] = {{1.3, 0.1, 0}, {0.8, 0.1, 0}, {3, 0, 0}};
  for (int k = 0; k < 3; ++k) {
    const double d[3] = {pts[k][0] - 1, pts[k][1], pts[k][2]};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double n[3] = {d[0] / len, d[1] / len, d[2] / len};  // -grad(object) / |grad(object)|
    double u[3] = {1, 0.5, 0};
    const double un = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
    const double object = 0.5 - len;
    const double s = (un >= 0 ? 1 : 0) * (object >= 0 ? 1 : 0) * 2 * un;
    const auto got = numbers(out[size_t(k)]);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[size_t(i)], u[i] - s * n[i], 1e-6) << k;
  }
}

TEST(NotesScripts, GridlessAdvectionEqualsItsMapAndSelmaIsClose) {
  const auto out = run_notes("gridless_selma.felt");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0], "true");
  EXPECT_EQ(out[1], "true true");
  // The map X_20(x), traced back step by step through the same sampled velocity.
  const Domain region({-2, -2, -2}, {4, 4, 4}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  const GridRef u = sample_to_grid(noisy_velocity(perlin(), {0.5f, 0.1f, 0.3f}, {0.2f, 0.7f, 0.4f}), region);
  float p[3] = {0.3f, 0.2f, 0.1f};
  // Xmap_n(x) = Xmap_{n-1}(x - dt u(x)): apply the steps from the newest inward.
  for (int i = 0; i < 20; ++i) {
    float v[3];
    float* outs[3] = {&v[0], &v[1], &v[2]};
    sample_grid(*u, Interpolation::Linear, 0, &p[0], &p[1], &p[2], 1, outs);
    for (int a = 0; a < 3; ++a) p[a] = p[a] - 0.05f * v[a];
  }
  const auto got = numbers(out[2]);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(got[size_t(a)], p[a], 1e-5);
}

// ch. 6.1: a blob of light gas rises, monotonically, and semi-Lagrangian advection
// (which does not conserve mass exactly: trilinear samples of a stretched field) keeps
// its mass within a few percent.
TEST(NotesScripts, BuoyantBlobRisesMonotonically) {
  const auto out = run_notes("buoyant.felt");
  ASSERT_EQ(out.size(), 12u);
  double previous = -1e9;
  const double first_mass = numbers(out[0])[0];
  EXPECT_NEAR(first_mass, 0.9375, 1e-6);  // 480 cells of 0.125^3 inside the sphere of radius 0.6
  for (const std::string& line : out) {
    const auto v = numbers(line);
    ASSERT_EQ(v.size(), 2u) << line;
    EXPECT_GT(v[1], previous) << line;
    previous = v[1];
    EXPECT_NEAR(v[0], first_mass, 0.06 * first_mass) << line;
  }
  EXPECT_GT(previous, -0.75);  // it rose by more than two cells
}

// ch. 6.1.1 as printed: the set-up is mirror symmetric (x -> -x) and hot/cold
// antisymmetric (y -> -y swaps them); after 24 frames both hold to float round-off.
// The masses match what the injections put in, less semi-Lagrangian's loss.
TEST(NotesScripts, HotColdKeepsItsSymmetriesAndMass) {
  const auto out = run_notes("hot_cold.felt");
  ASSERT_EQ(out.size(), 2u);
  const auto mass = numbers(out[0]);
  ASSERT_EQ(mass.size(), 3u);
  EXPECT_NEAR(mass[0], mass[1], 1e-5 * mass[0]);  // hot and cold alike
  EXPECT_NEAR(mass[0], mass[2], 0.08 * mass[2]);
  EXPECT_LE(mass[0], mass[2]);
  const auto asym = numbers(out[1]);
  ASSERT_EQ(asym.size(), 2u);
  EXPECT_LT(asym[0], 1e-5);
  EXPECT_LT(asym[1], 1e-5);
}

// ch. 6.2: the gridless densities, four lines as printed, agree with the gridded run
// while the flow is smooth (mass and centre of mass), and stay exactly symmetric.
TEST(NotesScripts, GridlessHotColdAgreesWithGridded) {
  const auto out = run_notes("gridless_hot_cold.felt");
  ASSERT_EQ(out.size(), 3u);
  const auto m = numbers(out[0]);
  ASSERT_EQ(m.size(), 4u);
  EXPECT_NEAR(m[0], m[2], 0.03 * m[0]);
  EXPECT_NEAR(m[1], m[3], 0.03 * m[1]);
  const auto c = numbers(out[1]);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_LT(c[0], -1.3);          // the hot gas has moved up from its source at -1.5 ...
  EXPECT_NEAR(c[0], c[1], 0.02);  // ... alike in both, to a tenth of a cell
  EXPECT_LT(numbers(out[2])[0], 1e-5);
}

// ch. 6.3: with reflect (eq. 6.6) or sticky (6.7) no gas gets into the slab or past it,
// where without the slab half of it rises above the slab's underside.
TEST(NotesScripts, SlabObstacleStopsTheFlow) {
  const auto out = run_notes("slab_obstacle.felt");
  ASSERT_EQ(out.size(), 3u);
  const auto none = numbers(out[0]), reflected = numbers(out[1]), sticky = numbers(out[2]);
  EXPECT_GT(none[2], 0.05);
  EXPECT_GT(none[3], 0.3);
  for (const auto& v : {reflected, sticky}) {
    ASSERT_EQ(v.size(), 4u);
    EXPECT_GT(v[0], 0.2 * v[1]);  // the gas is there, below the slab
    EXPECT_LT(v[2], 1e-6);
    EXPECT_LT(v[3], 1e-6);
  }
}

// ch. 8: the library's selma caches the map's displacement, so next to the boundary,
// where points are traced out of the region, the density stays near the truth; the
// notes' loop body (the map itself cached, background (0, 0, 0)) puts rho0's peak there.
// Inside, a uniform wind's linear map is cached exactly. mapdistortion measures
// det grad X - 1 (analytic for a linear compression), and a reset keeps the density.
TEST(NotesScripts, SelmaMapStaysRightAtTheBoundaryAndResets) {
  const auto out = run_notes("selma_boundary.felt");
  ASSERT_EQ(out.size(), 4u);
  const auto edge = numbers(out[0]), inside = numbers(out[1]), distortion = numbers(out[2]), reset = numbers(out[3]);
  ASSERT_EQ(edge.size(), 3u);
  EXPECT_LT(edge[0], 1e-3);         // ours: the density outside stayed at rest (rho0(-1.05))
  EXPECT_NEAR(edge[1], 1.0, 1e-6);  // the notes': X collapsed to the origin, rho0's peak
  EXPECT_LT(edge[2], 1e-6);         // the truth
  EXPECT_NEAR(inside[0], inside[1], 1e-5);
  EXPECT_NEAR(distortion[0], std::pow(1.05, 6) - 1, 1e-5);
  EXPECT_EQ(distortion[2], 0.0);
  EXPECT_LT(reset[0], 1e-6);
  EXPECT_NEAR(reset[1], 0.45, 1e-6);  // maximum(x) over the inner domain: its last cell centre
}

}  // namespace
}  // namespace felt
