// The volpath integrator (render/volpath.h) against references it did not compute:
// the white furnace, Beer-Lambert, the emission-only slab, the march for single
// scattering, thread counts, and the majorant guarantee over every render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "render/phase.h"
#include "render/renderer.h"
#include "test_util.h"
#include "util/error.h"
#include "util/parallel.h"

namespace felt {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Mean and standard error of the composite over a background of radiance `bg`
// (RGB + (1 - A) bg), channel c, over every pixel: each pixel an independent estimate.
struct Estimate {
  double mean = 0, error = 0;
};
Estimate composite(const Image& img, int c, double bg) {
  const size_t n = size_t(img.width) * size_t(img.height);
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < n; ++i) {
    const double v = double(img.rgba[4 * i + size_t(c)]) + (1 - double(img.rgba[4 * i + 3])) * bg;
    sum += v;
    sum2 += v * v;
  }
  Estimate e;
  e.mean = sum / double(n);
  e.error = std::sqrt(std::max(0.0, sum2 / double(n) - e.mean * e.mean) / double(n - 1));
  return e;
}

RenderSettings volpath(const Domain& bounds, int spp) {
  RenderSettings s;
  s.integrator = Integrator::VolPath;
  s.bounds = bounds;
  s.spp = spp;
  s.max_depth = 100000;
  return s;
}

const Domain& ball_bounds() {
  static const Domain d({-0.35f, -0.35f, -0.35f}, {0.7f, 0.7f, 0.7f}, {0, 0, 0}, {0.05f, 0.05f, 0.05f});
  return d;
}

// A ball of density `rho` with a noisy edge: any shape will do, as long as the medium
// does not absorb.
Field ball(float rho) {
  const Field x = identity();
  return Field(rho) * clamp(Field(8.0f) * (Field(0.3f) - length(x)) + Field(0.3f) * sin(Field(9.0f) * component(x, 0)),
                            Field(0.0f), Field(1.0f));
}

TEST(VolPath, WhiteFurnaceRendersTheSkyEverywhere) {
  // Albedo 1 under a sky of radiance 1: every pixel is 1, whatever the extinction.
  const Camera cam = Camera::perspective({0.2f, 0.1f, 1.6f}, {0, 0, 0}, {0, 1, 0}, 30, 8, 8);
  for (const float rho : {0.1f, 1.0f, 10.0f, 100.0f}) {
    RenderInputs in;
    in.density = ball(rho);
    RenderSettings s = volpath(ball_bounds(), 48);
    s.sky = Environment::constant(Vec3(1, 1, 1));
    RenderStats stats;
    const Image img = render(cam, in, {}, s, &stats);
    for (int c = 0; c < 3; ++c) {
      const Estimate e = composite(img, c, 1.0);
      EXPECT_NEAR(e.mean, 1.0, 3 * e.error + 1e-6) << "density " << rho << ", channel " << c;
    }
    EXPECT_EQ(stats.majorant_violations, 0u);
    EXPECT_GT(stats.tentative_collisions, 0u);
    if (rho >= 10) {  // the medium is seen: the camera rays' transmittance is not 1
      double alpha = 0;
      for (size_t i = 0; i < 64; ++i) alpha += img.rgba[4 * i + 3];
      EXPECT_GT(alpha / 64, 0.15) << rho;
    }
  }
}

class VolPathSky : public test::ScratchTest {};

TEST_F(VolPathSky, TheFurnaceHoldsUnderSkiesDrawnByNextEventEstimation) {
  // A gradient whose three colours are one, and a map of one value: skies that are
  // uniform but sampled as any gradient or map is, by shadow rays aimed at them weighed
  // against phase sampling. The furnace renders 1 only if the weights sum to 1 and each
  // technique's density is right.
  Image one;
  one.width = 16, one.height = 8;
  one.rgba.assign(size_t(16 * 8 * 4), 1.0f);
  const float black[3] = {0, 0, 0};
  write_image(at("one.exr"), one, black);
  const Camera cam = Camera::perspective({0.2f, 0.1f, 1.6f}, {0, 0, 0}, {0, 1, 0}, 30, 8, 8);
  const Environment skies[] = {Environment::gradient(Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1)),
                               Environment::latlong(at("one.exr"), 1, 33)};
  for (const Environment& sky : skies)
    for (const Phase& phase : {Phase::isotropic(), Phase::henyey_greenstein(0.7), Phase::fournier_forand(1.1, 3.6)}) {
      RenderInputs in;
      in.density = ball(6.0f);
      RenderSettings s = volpath(ball_bounds(), 32);
      s.sky = sky;
      s.phase = phase;
      RenderStats stats;
      const Image img = render(cam, in, {}, s, &stats);
      const Estimate e = composite(img, 1, 1.0);
      EXPECT_NEAR(e.mean, 1.0, 3 * e.error + 1e-6) << "phase " << int(phase.kind());
      EXPECT_EQ(stats.majorant_violations, 0u);
    }
}

TEST_F(VolPathSky, AVisibleSkyIsSeenThroughTheVolume) {
  // Rays that meet no medium see the sky's radiance in their direction; through an
  // absorbing slab of constant density, exp(-tau) of it; the image is opaque.
  const Environment sky = Environment::gradient(Vec3(0.2f, 0.4f, 1.0f), Vec3(1, 0.9f, 0.8f), Vec3(0.1f, 0.1f, 0.1f));
  const Camera cam = Camera::perspective({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 10, 12, 12);
  RenderInputs in;
  in.density = Field(0.7f);
  in.scattering = Field(Vec3(0, 0, 0));
  const Domain box({-0.2f, -0.2f, -0.2f}, {0.4f, 0.4f, 0.4f}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  RenderSettings s = volpath(box, 2);
  s.sky = sky;
  s.sky_visible = true;
  const Image img = render(cam, in, {}, s);
  // The corner pixel misses the box: the sky along its (jittered) rays, near its centre's.
  const Ray corner = cam.ray(0.5f, 0.5f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.pixel(0, 0)[c], sky.radiance(corner.direction)[c], 0.02f);
  EXPECT_EQ(img.pixel(0, 0)[3], 1.0f);
  // The centre pixel looks through 0.4 of density 0.7: all that reaches it is the sky.
  const Ray centre = cam.ray(6.0f, 6.0f);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(img.pixel(6, 6)[c], std::exp(-0.7 * 0.4) * sky.radiance(centre.direction)[c], 0.01);
  EXPECT_EQ(img.pixel(6, 6)[3], 1.0f);
}

TEST(VolPath, FinerMajorantsTrackMoreEfficientlyWithoutBias) {
  // The furnace with majorants of 14 zones a side (the default here: 0.05 steps of 8
  // over 0.7) and of 96: both render 1, with no violation, and the finer zones waste
  // fewer tentative collisions on the ball's soft, noisy edge.
  const Camera cam = Camera::perspective({0.2f, 0.1f, 1.6f}, {0, 0, 0}, {0, 1, 0}, 30, 8, 8);
  RenderInputs in;
  in.density = ball(10.0f);
  double efficiency[2];
  for (int k = 0; k < 2; ++k) {
    RenderSettings s = volpath(ball_bounds(), 48);
    s.step = 0.05f / 8;
    s.sky = Environment::constant(Vec3(1, 1, 1));
    s.majorant_resolution = k == 0 ? 0 : 96;
    RenderStats stats;
    const Image img = render(cam, in, {}, s, &stats);
    const Estimate e = composite(img, 0, 1.0);
    EXPECT_NEAR(e.mean, 1.0, 3 * e.error + 1e-6) << "majorantres " << s.majorant_resolution;
    EXPECT_EQ(stats.majorant_violations, 0u);
    efficiency[k] = stats.tracking_efficiency;
  }
  EXPECT_GT(efficiency[1], efficiency[0] + 0.1) << efficiency[0] << " -> " << efficiency[1];
  RenderSettings s = volpath(ball_bounds(), 1);
  s.majorant_resolution = 600;
  EXPECT_THROW(render(cam, in, {}, s), Error);
}

// A slab 0 <= z <= L seen along -z by an orthographic camera, as the march's tests use.
const Domain& slab() {
  static const Domain d({-1, -1, 0}, {2, 2, 0.8f}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  return d;
}
Camera slab_camera() { return Camera::orthographic({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 1.0f, 8, 8); }

TEST(VolPath, AbsorbingAndEmittingSlabsAreBeerLambert) {
  // Albedo 0: A = 1 - exp(-kappa rho L), and the emission C_E rho integrates to
  // C_E / kappa (1 - exp(-kappa rho L)).
  const float rho = 1.3f, kappa = 1.7f, L = 0.8f;
  const Vec3 ce(0.5f, 1.0f, 0.25f);
  RenderInputs in;
  in.density = Field(rho);
  in.emission = Field(ce);
  in.scattering = Field(Vec3(0, 0, 0));
  RenderSettings s = volpath(slab(), 256);
  s.kappa = kappa;
  RenderStats stats;
  const Image img = render(slab_camera(), in, {}, s, &stats);
  const double T = std::exp(-double(kappa) * rho * L);
  double alpha = 0;
  for (size_t i = 0; i < 64; ++i) alpha += img.rgba[4 * i + 3];
  // One constant density throughout: ratio tracking crosses it in closed form.
  EXPECT_NEAR(alpha / 64, 1 - T, 1e-5);
  for (int c = 0; c < 3; ++c) {
    const Estimate e = composite(img, c, 0.0);
    EXPECT_NEAR(e.mean, ce[c] / kappa * (1 - T), 3 * e.error + 1e-6) << "channel " << c;
    EXPECT_GT(e.error, 0.0);
  }
  EXPECT_EQ(stats.majorant_violations, 0u);
}

TEST(VolPath, AovsReadTheFirstScatteringAndTheVariance) {
  // A dense slab of one albedo seen head on: every sample scatters first near its face,
  // at an exponential depth of mean 1 / extinction past it.
  const float rho = 50;
  const Vec3 albedo(0.9f, 0.5f, 0.2f);
  RenderInputs in;
  in.density = Field(rho);
  in.scattering = Field(albedo);
  in.emission = Field(Vec3(0.3f, 0.3f, 0.3f));
  Light sun;
  sun.direction = normalize(Vec3(0.3f, -0.2f, -1));
  RenderSettings s = volpath(slab(), 64);
  const Image img = render(slab_camera(), in, {sun}, s);
  const ImageLayer *a = img.layer("albedo"), *depth = img.layer("depth"), *t = img.layer("transmittance"),
                   *var = img.layer("variance"), *n = img.layer("samples");
  ASSERT_TRUE(a && depth && t && var && n);
  double mean_depth = 0, mean_var = 0, mean = 0, mean2 = 0;
  const size_t pixels = 64;
  for (size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(a->at(i)[c], albedo[c]) << i;  // every sample scattered
    EXPECT_NEAR(t->at(i)[0], 1 - img.rgba[4 * i + 3], 1e-6);
    EXPECT_EQ(n->at(i)[0], 64.0f);
    mean_depth += depth->at(i)[0] / double(pixels);
    mean_var += var->at(i)[0] / double(pixels);
    mean += img.rgba[4 * i] / double(pixels);
    mean2 += double(img.rgba[4 * i]) * img.rgba[4 * i] / double(pixels);
  }
  // The camera is 5 from the slab's near face at z = 0.8.
  EXPECT_NEAR(mean_depth, 4.2 + 1 / double(rho), 0.002);
  // Each pixel's estimated variance against the spread of the pixels, which are
  // independent estimates of one value (its sample variance is within ~18% at 64).
  const double spread = (mean2 - mean * mean) * double(pixels) / double(pixels - 1);
  EXPECT_GT(spread, 0.0);
  EXPECT_NEAR(mean_var, spread, 0.35 * spread) << "the estimated variance of a pixel's mean";
}

TEST(VolPath, AdaptiveSamplingStopsPixelsAtTheNoiseThreshold) {
  // Left of the image an empty box (no noise at all), right of it a scattering ball.
  // Pixels that stop after min_spp paths have the bits of a render of min_spp paths;
  // those that take them all, the bits of a render of spp (the same random numbers).
  RenderInputs in;
  const Field x = identity();
  in.density =
      Field(8.0f) * clamp(Field(6.0f) * (Field(0.25f) - length(x - Field(Vec3(0.3f, 0, 0)))), Field(0.0f), Field(1.0f));
  in.scattering = Field(Vec3(0.9f, 0.9f, 0.9f));
  Light sun;
  sun.direction = normalize(Vec3(-1, -0.8f, -0.6f));
  const Domain bounds({-0.6f, -0.35f, -0.35f}, {1.2f, 0.7f, 0.7f}, {0, 0, 0}, {0.05f, 0.05f, 0.05f});
  const Camera cam = Camera::perspective({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 30, 24, 16);
  RenderSettings s = volpath(bounds, 48);
  s.min_spp = 8;
  s.noise = 1e-4f;  // too strict for any lit pixel: they all take 48
  const Image adaptive = render(cam, in, {sun}, s);
  s.noise = 0;
  const Image full = render(cam, in, {sun}, s);
  s.spp = 8;
  const Image least = render(cam, in, {sun}, s);
  const ImageLayer* n = adaptive.layer("samples");
  int stopped = 0, ran = 0;
  for (size_t i = 0; i < size_t(24 * 16); ++i) {
    const float took = n->at(i)[0];
    const Image& same = took == 8 ? least : full;
    ASSERT_TRUE(took == 8 || took == 48) << took;
    (took == 8 ? stopped : ran) += 1;
    EXPECT_EQ(std::memcmp(&adaptive.rgba[4 * i], &same.rgba[4 * i], 4 * sizeof(float)), 0) << "pixel " << i;
  }
  EXPECT_GT(stopped, 24 * 16 / 4);  // the empty left
  EXPECT_GT(ran, 24 * 16 / 8);      // the ball
  // A looser threshold: the lit pixels stop in between, each within it.
  s.spp = 256;
  s.noise = 0.1f;
  RenderStats stats;
  const Image loose = render(cam, in, {sun}, s, &stats);
  int between = 0;
  for (size_t i = 0; i < size_t(24 * 16); ++i)
    between += loose.layer("samples")->at(i)[0] > 8 && loose.layer("samples")->at(i)[0] < 256;
  EXPECT_GE(between, 8);  // of the ball's ~40 lit pixels (24 with this seed)
  EXPECT_LT(stats.mean_spp, 256.0);
  EXPECT_LE(stats.noise, 0.1);
}

TEST(VolPath, OneScatteringConvergesToTheMarch) {
  // A lit heterogeneous slab with maxdepth 1 and kappa 1: volpath's estimate of single
  // scattering is the march's integral (isotropic P = 1 there, 1 / (4 pi) times a light
  // of irradiance 4 pi here), which the march computes to its step's accuracy.
  const Field x = identity();
  RenderInputs in;
  // Varying along the view only, so volpath's jittered pixels see what the march's
  // centres do.
  in.density = Field(0.9f) + Field(0.6f) * sin(Field(9.0f) * component(x, 2));
  in.scattering = Field(Vec3(0.8f, 0.6f, 0.4f));
  Light sun;
  sun.direction = normalize(Vec3(-0.3f, -0.4f, -1.0f));
  sun.color = Vec3(1.0f, 0.9f, 0.8f);
  RenderSettings march;
  march.bounds = slab();
  march.step = 0.0005f;
  march.threshold = 0;
  // Every pixel sees the same (the slab varies along the view only, and the light rays
  // leave through its top), so the march needs few.
  const Image want = render(Camera::orthographic({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 1.0f, 2, 2), in, {sun}, march);
  RenderSettings s = volpath(slab(), 512);
  s.max_depth = 1;
  RenderStats stats;
  const Image got = render(slab_camera(), in, {sun}, s, &stats);
  for (int c = 0; c < 3; ++c) {
    double m = 0;
    for (size_t i = 0; i < 4; ++i) m += want.rgba[4 * i + size_t(c)];
    m /= 4;
    EXPECT_NEAR(want.rgba[size_t(c)], m, 1e-6 * m);  // as said
    const Estimate e = composite(got, c, 0.0);
    EXPECT_NEAR(e.mean, m, 3 * e.error + 2e-3 * m) << "channel " << c;
  }
  EXPECT_EQ(stats.majorant_violations, 0u);
}

// Chandrasekhar's H-function of isotropic scattering with albedo w, at mu in (0, 1], from
// its equation H(mu) = 1 / (1 - (w / 2) mu int_0^1 H(m) / (mu + m) dm), iterated on a
// midpoint grid (independent of the renderer).
double chandrasekhar_h(double w, double mu) {
  constexpr int kNodes = 400;  // to six digits for w <= 0.99 (1000 nodes, 300 iterations agree)
  std::vector<double> m(kNodes), h(kNodes, 1.0);
  for (int i = 0; i < kNodes; ++i) m[size_t(i)] = (i + 0.5) / kNodes;
  auto integral = [&](double at) {
    double sum = 0;
    for (int i = 0; i < kNodes; ++i) sum += h[size_t(i)] / (at + m[size_t(i)]);
    return sum / kNodes;
  };
  for (int it = 0; it < 100; ++it) {
    std::vector<double> next(kNodes);
    for (int i = 0; i < kNodes; ++i) next[size_t(i)] = 1 / (1 - w / 2 * m[size_t(i)] * integral(m[size_t(i)]));
    h = next;
  }
  return 1 / (1 - w / 2 * mu * integral(mu));
}

TEST(VolPath, HalfSpaceReflectsChandrasekharsSolution) {
  // A homogeneous isotropic half-space (deep and wide enough to be one: 60 mean free
  // paths) lit and seen along its normal: reflected radiance w E / (4 pi) mu0 / (mu + mu0)
  // H(mu) H(mu0) for irradiance E = 4 pi (a light of colour 1) and mu = mu0 = 1, that
  // is w H(1)^2 / 2; with one scattering, w / 2.
  const Domain half({-60, -60, -60}, {120, 120, 60}, {0, 0, 0}, {1, 1, 1});
  const Camera cam = Camera::orthographic({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 0.5f, 16, 16);
  Light sun;
  sun.direction = Vec3(0, 0, -1);
  const int spp = test::full_size() ? 384 : 16;
  for (const double w : {0.5, 0.9, 0.99}) {
    RenderInputs in;
    in.density = Field(1.0f);
    in.scattering = Field(Vec3(float(w), float(w), float(w)));
    for (const int depth : {1, 100000}) {
      RenderSettings s = volpath(half, spp);
      s.step = 1;  // zones of 8 mean free paths: all one constant
      s.max_depth = depth;
      RenderStats stats;
      const Image img = render(cam, in, {sun}, s, &stats);
      const double h = chandrasekhar_h(w, 1.0);
      const double want = depth == 1 ? w / 2 : w * h * h / 2;
      const Estimate e = composite(img, 0, 0.0);
      // Within 1% at the full size (the standard error there is under a third of it).
      if (test::full_size()) { EXPECT_LT(3 * e.error, 0.01 * want) << "albedo " << w; }
      EXPECT_NEAR(e.mean, want, std::max(0.01 * want, 3 * e.error))
          << "albedo " << w << ", maxdepth " << depth << ", H(1) = " << h;
      EXPECT_EQ(stats.majorant_violations, 0u);
    }
  }
}

TEST(VolPath, SameBitsOnAnyThreadCount) {
  RenderInputs in;
  in.density = ball(6.0f);
  in.scattering = Field(Vec3(0.9f, 0.7f, 0.5f));
  in.emission = Field(Vec3(0.05f, 0.02f, 0.0f));
  Light sun;
  sun.direction = normalize(Vec3(-1, -0.8f, -0.6f));
  RenderSettings s = volpath(ball_bounds(), 4);
  s.sky = Environment::constant(Vec3(0.2f, 0.3f, 0.5f));
  s.phase = Phase::henyey_greenstein(0.4);
  const Camera cam = Camera::perspective({0.2f, 0.1f, 1.6f}, {0, 0, 0}, {0, 1, 0}, 30, 40, 24);
  auto on = [&](int threads) {
    set_thread_count(threads);
    Image img = render(cam, in, {sun}, s);
    set_thread_count(0);
    return img;
  };
  // The bits of RGBA and of every layer.
  auto expect_same = [](const Image& a, const Image& b, const char* what) {
    ASSERT_EQ(a.rgba.size(), b.rgba.size()) << what;
    EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0) << what;
    ASSERT_EQ(a.layers.size(), b.layers.size()) << what;
    for (size_t k = 0; k < a.layers.size(); ++k)
      EXPECT_EQ(
          std::memcmp(a.layers[k].values.data(), b.layers[k].values.data(), a.layers[k].values.size() * sizeof(float)),
          0)
          << what << ", layer " << a.layers[k].name;
  };
  const Image one = on(1);
  expect_same(one, on(3), "3 threads");
  expect_same(one, on(0), "all cores");
  // Adaptive sampling and a gradient sky's shadow rays too.
  s.noise = 0.02f;
  s.min_spp = 4;
  s.spp = 64;
  s.sky = Environment::gradient(Vec3(0.2f, 0.3f, 0.5f), Vec3(0.8f, 0.8f, 0.7f), Vec3(0.1f, 0.1f, 0.1f));
  expect_same(on(1), on(3), "adaptive, 3 threads");
}

TEST(VolPath, ForwardScatteringPhaseFunctionsAreSampledWithoutBias) {
  // The furnace again with Henyey-Greenstein (sampled exactly) and Fournier-Forand
  // (sampled uniformly, weighted): a phase function only redistributes light.
  const Camera cam = Camera::perspective({0.2f, 0.1f, 1.6f}, {0, 0, 0}, {0, 1, 0}, 30, 8, 8);
  for (const Phase& phase :
       {Phase::henyey_greenstein(0.8), Phase::henyey_greenstein(-0.5), Phase::fournier_forand(1.1, 3.6)}) {
    RenderInputs in;
    in.density = ball(8.0f);
    RenderSettings s = volpath(ball_bounds(), 48);
    s.sky = Environment::constant(Vec3(1, 1, 1));
    s.phase = phase;
    const Image img = render(cam, in, {}, s);
    const Estimate e = composite(img, 0, 1.0);
    EXPECT_NEAR(e.mean, 1.0, 3 * e.error + 1e-6) << "phase " << int(phase.kind()) << " g " << phase.g();
  }
}

// The sampler's draws, weighted, against the phase function integrated over bins of
// theta (packed toward the forward peak): sum of weights in a bin / draws estimates the
// bin's share of the sphere's scattering, the integral of 2 pi p(theta) sin(theta).
TEST(VolPath, PhaseSamplersDrawTheirPhaseFunctions) {
  for (const Phase& phase : {Phase::isotropic(), Phase::henyey_greenstein(0.9), Phase::henyey_greenstein(-0.5),
                             Phase::fournier_forand(1.05, 3.5), Phase::fournier_forand(1.1, 4.2)}) {
    const PhaseSampler sampler(phase);
    constexpr int kBins = 24, kDraws = 400000;
    auto edge = [](int i) { return kPi * std::pow(double(i) / kBins, 2); };
    // What felt phaseplot draws (figures A.1, A.2): density per steradian in each bin,
    // times the bin's solid angle.
    std::vector<double> edges, want(kBins, 0.0);
    for (int b = 0; b <= kBins; ++b) edges.push_back(edge(b));
    std::vector<double> got = sampled_density(sampler, edges, kDraws);
    for (int b = 0; b < kBins; ++b) got[size_t(b)] *= 2 * kPi * (std::cos(edge(b)) - std::cos(edge(b + 1)));
    for (int b = 0; b < kBins; ++b) {
      const int m = 2000;  // the midpoint rule in theta, fine enough for the peak
      for (int k = 0; k < m; ++k) {
        const double t = edge(b) + (edge(b + 1) - edge(b)) * (k + 0.5) / m;
        const double p = phase.kind() == PhaseKind::Isotropic ? 1 / (4 * kPi) : phase.at_angle(t);
        want[size_t(b)] += 2 * kPi * p * std::sin(t) * (edge(b + 1) - edge(b)) / m;
      }
    }
    for (int b = 0; b < kBins; ++b)
      EXPECT_NEAR(got[size_t(b)], want[size_t(b)], 0.01 * want[size_t(b)] + 2e-4)
          << "phase " << int(phase.kind()) << " g " << phase.g() << " mu " << phase.mu() << ", bin " << b;
  }
}

TEST(VolPath, UnboundedDensitiesAndNoExtinctionAreClearErrors) {
  RenderInputs in;
  in.density = Field(1.0f) / component(identity(), 0);  // unbounded where x = 0
  RenderSettings s = volpath(ball_bounds(), 1);
  const Camera cam = Camera::perspective({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 30, 4, 4);
  try {
    render(cam, in, {}, s);
    ADD_FAILURE() << "an unbounded density rendered";
  } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find("finite bound"), std::string::npos) << e.what(); }
  in.density = Field(1.0f);
  s.kappa = 0;
  EXPECT_THROW(render(cam, in, {}, s), Error);
  s.kappa = 1;
  s.spp = 0;
  EXPECT_THROW(render(cam, in, {}, s), Error);
}

}  // namespace
}  // namespace felt
