// The renderer against closed forms (appendix A): transmittance, emission, lighting,
// phase functions, sampling orders, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "field/eval_batch.h"
#include "grid/cache.h"
#include "math/hash_rng.h"
#include "noise/noise_fields.h"
#include "render/empty_space.h"
#include "render/ray_box.h"
#include "render/renderer.h"
#include "test_util.h"
#include "util/error.h"
#include "util/parallel.h"

namespace felt {
namespace {

using test::kPi;

// A slab 0 <= z <= L (laterally [-1, 1]^2) seen by an orthographic camera looking down -z.
struct Slab {
  float L = 0.8f;
  Domain bounds() const { return Domain({-1, -1, 0}, {2, 2, L}, {0, 0, 0}, {0.1f, 0.1f, 0.1f}); }
  Camera camera(int w = 8, int h = 8) const {
    return Camera::orthographic({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 1.0f, w, h);
  }
};

RenderSettings settings_for(const Domain& bounds, float step, float kappa = 1) {
  RenderSettings s;
  s.bounds = bounds;
  s.step = step;
  s.kappa = kappa;
  s.threshold = 0;
  return s;
}

TEST(Render, HomogeneousSlabTransmittanceForAnyStep) {
  const Slab slab;
  const float rho = 1.7f, kappa = 1.3f;
  for (float step : {0.8f, 0.3f, 0.07f, 0.013f}) {  // 0.3 does not divide 0.8
    RenderInputs in;
    in.density = Field(rho);
    const Image img = render(slab.camera(), in, {}, settings_for(slab.bounds(), step, kappa));
    const double alpha = 1 - std::exp(-double(kappa) * rho * slab.L);
    EXPECT_NEAR(img.pixel(3, 4)[3], alpha, 2e-6) << "step " << step;
  }
}

TEST(Render, SphereChordTransmittance) {
  const float R = 0.6f, rho = 2.0f;
  RenderInputs in;
  in.density = Field(rho) * mask(Field(R) - length(identity()));
  const Domain bounds({-R, -R, -R}, {2 * R, 2 * R, 2 * R}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  const int w = 16;
  const Camera cam = Camera::orthographic({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 2 * R, w, w);
  const float step = 2e-4f;
  const Image img = render(cam, in, {}, settings_for(bounds, step));
  for (int px : {8, 10, 12, 14}) {
    const Ray ray = cam.ray(float(px) + 0.5f, 8.5f);
    const double b = std::hypot(double(ray.origin.x), double(ray.origin.y));  // impact parameter
    if (b >= R) continue;
    const double want = 1 - std::exp(-rho * 2 * std::sqrt(R * R - b * b));
    // A hard edge is found to within one step at each end.
    EXPECT_NEAR(img.pixel(px, 8)[3], want, 2 * rho * step * 1.5) << px;
  }
}

// The march takes several steps of a ray per round (render/integrator.cpp); a ray must
// still stop at the step where T first falls below the threshold, with the bits of a
// march that takes one step at a time and stops there, written out here.
TEST(Render, ThresholdStopsAtTheStepAOneStepMarchStopsAt) {
  const Field x = identity();
  Field density = Field(3.0f) * mask(Field(0.35f) - length(x - Field(Vec3(0.2f, 0.1f, 0))));
  density = max(density, Field(1.5f) * mask(Field(0.3f) - length(x - Field(Vec3(-0.3f, -0.2f, 0.2f)))));
  const Vec3 ce(0.4f, 0.7f, 1.0f);
  RenderInputs in;
  in.density = density;
  in.emission = Field(ce);
  const Domain bounds({-0.8f, -0.8f, -0.8f}, {1.6f, 1.6f, 1.6f}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  const Camera cam = Camera::perspective({0.2f, 0.3f, 3}, {0, 0, 0}, {0, 1, 0}, 35, 24, 18);
  const float kappa = 2, step = 0.013f;
  const Tape tape = compile({density});
  const auto ev = make_point_evaluator(tape);
  for (const float threshold : {0.0f, 0.05f, 0.4f}) {
    RenderSettings s = settings_for(bounds, step, kappa);
    s.threshold = threshold;
    const Image img = render(cam, in, {}, s);
    int stopped = 0;
    for (int py = 0; py < cam.height(); ++py)
      for (int px = 0; px < cam.width(); ++px) {
        const Ray ray = cam.ray(float(px) + 0.5f, float(py) + 0.5f);
        float t0, t1, T = 1;
        Vec3 L;
        if (intersect(bounds, ray, t0, t1) && t1 > t0)
          for (int k = 0;; ++k) {
            const float start = t0 + float(k) * step;
            if (start >= t1) break;
            if (T < threshold) {
              ++stopped;
              break;
            }
            const float len = std::min(step, t1 - start);
            const Vec3 p = ray.origin + ray.direction * start;
            float rho;
            float* out = &rho;
            ev->eval(&p.x, &p.y, &p.z, 1, &out);
            rho = std::max(0.0f, rho);
            if (!(rho > 0)) continue;
            const float depth = kappa * rho * len;
            L += ce * (T * float(-std::expm1(-double(depth)) / double(kappa)));
            T *= std::exp(-depth);
          }
        const float* got = img.pixel(px, py);
        const float want[4] = {L.x, L.y, L.z, 1 - T};
        EXPECT_EQ(std::memcmp(got, want, sizeof want), 0)
            << "pixel " << px << ", " << py << ", threshold " << threshold;
      }
    if (threshold > 0.3f) {
      EXPECT_GT(stopped, 20);  // the case is exercised
    }
  }
}

TEST(Render, ExposureScalesTheLightNotTheAlpha) {
  const Slab slab;
  RenderInputs in;
  in.density = Field(0.7f);
  in.emission = Field(Vec3(0.3f, 0.6f, 0.9f));
  RenderSettings s = settings_for(slab.bounds(), 0.05f);
  const Image plain = render(slab.camera(), in, {}, s);
  s.exposure = 1;  // one stop: twice the light, every bit (a power of two)
  const Image brighter = render(slab.camera(), in, {}, s);
  ASSERT_EQ(plain.rgba.size(), brighter.rgba.size());
  for (size_t i = 0; i < plain.rgba.size(); ++i)
    EXPECT_EQ(brighter.rgba[i], i % 4 == 3 ? plain.rgba[i] : 2 * plain.rgba[i]) << i;
  s.exposure = NAN;
  EXPECT_THROW(render(slab.camera(), in, {}, s), Error);
}

TEST(Render, EmissionOnlySlabIsExactForAnyNumberOfSteps) {
  const Slab slab;
  const float rho = 0.9f, kappa = 2.0f;
  const Vec3 ce(0.3f, 0.6f, 0.9f);
  for (float step : {0.8f, 0.25f, 0.01f}) {
    RenderInputs in;
    in.density = Field(rho);
    in.emission = Field(ce);
    const Image img = render(slab.camera(), in, {}, settings_for(slab.bounds(), step, kappa));
    const double f = (1 - std::exp(-double(kappa) * rho * slab.L)) / kappa;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.pixel(2, 2)[c], ce[c] * f, 2e-6) << step;
  }
}

TEST(Render, EmissionIdentityForHeterogeneousDensity) {
  // For constant C_E and any density: C + (C_E / kappa) T_final = C_E / kappa.
  const Slab slab;
  const float kappa = 1.5f;
  const Vec3 ce(0.5f, 1.0f, 0.25f);
  RenderInputs in;
  in.density = Field(2.0f) * abs(fractal_sum(perlin(), 3, 3, 2, 0.5f));
  in.emission = Field(ce);
  for (Sampling mode : {Sampling::Constant, Sampling::Linear, Sampling::Jittered, Sampling::Subdivide}) {
    RenderSettings s = settings_for(slab.bounds(), 0.03f, kappa);
    s.sampling = mode;
    const Image img = render(slab.camera(), in, {}, s);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) {
        const float* p = img.pixel(x, y);
        const double T = 1 - p[3];
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c] + ce[c] / kappa * T, ce[c] / kappa, 1e-5);
      }
  }
}

// Sum over the march steps of f(s_j) (1 - dT_j) / kappa, for constant density.
double discrete(float L, float step, double kr, double kappa, const std::function<double(double)>& f) {
  double sum = 0;
  for (double s = 0; s < L - 1e-9; s += step) {
    const double ds = std::min(double(step), L - s);
    sum += f(s) * std::exp(-kr * s) * (1 - std::exp(-kr * ds)) / kappa;
  }
  return sum;
}

TEST(Render, LitSlabMatchesClosedFormsBackFrontAndSide) {
  const Slab slab;
  const float rho = 1.2f, kappa = 1.0f, step = 0.02f;
  const double kr = kappa * rho, L = slab.L;
  RenderInputs in;
  in.density = Field(rho);
  in.scattering = Field(Vec3(1, 1, 1));
  const RenderSettings s = settings_for(slab.bounds(), step, kappa);
  auto lit = [&](const Vec3& travel) {
    Light l;
    l.kind = Light::Kind::Directional;
    l.direction = normalize(travel);
    return render(slab.camera(), in, {l}, s);
  };
  // Back-lit: light travels toward the camera (+z), T_L(s) = exp(-kr (L - s)).
  const double back = discrete(slab.L, step, kr, kappa, [&](double d) { return std::exp(-kr * (L - d)); });
  EXPECT_NEAR(lit({0, 0, 1}).pixel(4, 4)[0], back, 1e-5);
  EXPECT_NEAR(back, rho * L * std::exp(-kr * L), 2e-2 * back);  // the continuous limit
  // Front-lit: light travels with the view (-z), T_L(s) = exp(-kr s).
  const double front = discrete(slab.L, step, kr, kappa, [&](double d) { return std::exp(-kr * d); });
  EXPECT_NEAR(lit({0, 0, -1}).pixel(4, 4)[0], front, 1e-5);
  EXPECT_NEAR(front, (1 - std::exp(-2 * kr * L)) / (2 * kappa), 2e-2 * front);
  // Side-lit: light travels along +x; T_L = exp(-kr (x - xmin)) is constant along the ray.
  const Image side = lit({1, 0, 0});
  const Camera cam = slab.camera();
  for (int px : {1, 4, 6}) {
    const Ray r = cam.ray(float(px) + 0.5f, 4.5f);
    const double want = std::exp(-kr * (r.origin.x + 1)) * (1 - std::exp(-kr * L)) / kappa;
    EXPECT_NEAR(side.pixel(px, 4)[0], want, 1e-5) << px;
  }
}

// The packet marcher with exact shadows against a one-ray-at-a-time march written out
// here: a heterogeneous medium, so light-march densities differ from view-march ones
// (a marcher that mixed them up would show stripes).
TEST(Render, ExactShadowsMatchAPerPixelReferenceMarch) {
  const Domain bounds({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  const Field ball = Field(0.6f) - length(identity() - Field(Vec3(0.1f, 0, 0)));
  RenderInputs in;
  in.density = Field(6.0f) * clamp(Field(4.0f) * ball, Field(0.0f), Field(1.0f));
  Light l;
  l.direction = normalize(Vec3(-1, -0.4f, -0.6f));
  RenderSettings s = settings_for(bounds, 0.03f);
  s.shadow_step = 0.05f;
  const Camera cam = Camera::perspective({0.2f, 0.3f, 3}, {0, 0, 0}, {0, 1, 0}, 40, 20, 20);
  const Image img = render(cam, in, {l}, s);
  Tape density = compile({in.density});
  BatchEvaluator ev(density);
  auto rho_at = [&](const Vec3& p) {
    float v;
    float* o = &v;
    ev.eval(&p.x, &p.y, &p.z, 1, &o);
    return std::max(0.0f, v);
  };
  auto light_t = [&](const Vec3& p) {
    float t0, t1;
    const Vec3 d = -l.direction;
    if (!intersect(bounds, {p, d}, t0, t1)) return 1.0;
    const float left = std::max(0.0f, t1);
    double tau = 0;
    for (int k = 0; float(k) * *s.shadow_step < left; ++k) {
      const float start = float(k) * *s.shadow_step, len = std::min(*s.shadow_step, left - start);
      tau += rho_at(p + d * (start + 0.5f * len)) * len;
    }
    return std::exp(-tau);
  };
  const double phase = s.phase(double(dot(cam.ray(10, 10).direction, -l.direction)));
  int lit_pixels = 0;
  for (int py = 0; py < 20; ++py)
    for (int px = 0; px < 20; ++px) {
      const Ray r = cam.ray(float(px) + 0.5f, float(py) + 0.5f);
      float t0, t1;
      double L = 0, T = 1;
      if (intersect(bounds, r, t0, t1))
        for (int k = 0; t0 + float(k) * s.step < t1; ++k) {
          const float start = t0 + float(k) * s.step, len = std::min(s.step, t1 - start);
          const Vec3 p = r.origin + r.direction * start;
          const float rho = rho_at(p);
          if (rho == 0) continue;
          const double ph = s.phase(double(dot(r.direction, -l.direction)));
          L += ph * light_t(p) * T * -std::expm1(-double(rho * len));
          T *= std::exp(-double(rho * len));
        }
      EXPECT_NEAR(img.pixel(px, py)[0], L, 1e-4 + 1e-3 * L) << px << "," << py;
      EXPECT_NEAR(img.pixel(px, py)[3], 1 - T, 1e-4) << px << "," << py;
      lit_pixels += L > 0.1 * phase;
    }
  EXPECT_GT(lit_pixels, 40);  // the ball is lit, not just opaque
}

// Empty-space skipping only drops steps with no density, so it must not change a bit,
// whatever the sampling, shadows, lights or the orientation of the bounds; and on a
// sparse scene it must drop most of the work.
TEST(Render, SkippingEmptySpaceChangesNoBitAndSavesWork) {
  const Domain tilted({-1.5f, -1.2f, -1.4f}, {3, 2.6f, 2.8f}, {0.2f, -0.3f, 0.1f}, {0.1f, 0.1f, 0.1f});
  const Domain straight({-1.5f, -1.5f, -1.5f}, {3, 3, 3}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  const Field x = identity();
  // Two puffs: one procedural (noise-displaced), one cached, in a mostly empty box.
  const Field puff =
      Field(0.35f) - length(x - Field(Vec3(0.4f, 0.2f, 0))) + Field(0.15f) * abs(fractal_sum(perlin(), 3, 3, 2, 0.5f));
  const Domain cd({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.05f, 0.05f, 0.05f});
  const Field cached = grid_field(sample_to_grid(Field(0.3f) - length(x + Field(Vec3(0.5f, 0.3f, 0.2f))), cd, -1.0f));
  RenderInputs in;
  in.density = Field(8.0f) * clamp(Field(4.0f) * max(puff, cached), Field(0.0f), Field(1.0f));
  in.emission = Field(Vec3(0.05f, 0.04f, 0.03f));
  Light sun;
  sun.direction = normalize(Vec3(-1, -0.6f, -0.4f));
  Light bulb;
  bulb.kind = Light::Kind::Point;
  bulb.position = Vec3(2.5f, 1.0f, 1.5f);  // outside the bounds: its rays enter them
  struct Case {
    Sampling sampling;
    Shadows shadows;
    const Domain* bounds;
    bool ortho;
  };
  const Case cases[] = {{Sampling::Constant, Shadows::Exact, &straight, false},
                        {Sampling::Linear, Shadows::Grid, &tilted, false},
                        {Sampling::Jittered, Shadows::Exact, &tilted, true},
                        {Sampling::Subdivide, Shadows::Grid, &straight, true},
                        {Sampling::Jittered, Shadows::Grid, &tilted, false}};
  for (const Case& c : cases) {
    RenderSettings s = settings_for(*c.bounds, 0.03f);
    s.sampling = c.sampling;
    s.samples = 3;
    s.shadows = c.shadows;
    s.shadow_resolution = 24;
    s.shadow_step = 0.05f;
    s.threshold = 1e-3f;
    // A shadow grid wider than the bounds: its cells outside march in through them.
    if (c.shadows == Shadows::Grid) s.shadow_domain = Domain({-2, -2, -2}, {4, 4, 4}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
    const Camera cam = c.ortho ? Camera::orthographic({0.3f, 0.5f, 4}, {0, 0, 0}, {0, 1, 0}, 3.2f, 40, 32)
                               : Camera::perspective({0.6f, 0.4f, 4}, {0, 0, 0}, {0, 1, 0}, 45, 40, 32);
    RenderStats skipped, full;
    const Image a = render(cam, in, {sun, bulb}, s, &skipped);
    s.skip_empty = false;
    const Image b = render(cam, in, {sun, bulb}, s, &full);
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0)
        << "sampling " << int(c.sampling) << ", shadows " << int(c.shadows);
    EXPECT_GT(skipped.empty_fraction, 0.6);
    EXPECT_LT(double(skipped.samples), 0.5 * double(full.samples));
    double alpha = 0;
    for (size_t i = 3; i < a.rgba.size(); i += 4) alpha += a.rgba[i];
    EXPECT_GT(alpha, 20.0);  // the puffs are in the picture
  }
}

// The spans a ray gets cover every point of it where the density is positive: inside
// rotated bounds, from outside them, and for rays that start inside or leave early.
// Rays jump across the empty cube a zone's distance guarantees, so the distance must
// never exceed the true one: the two-pass transform against brute force, on sparse and
// dense random occupancy, odd shapes and an empty grid.
TEST(EmptySpace, ChessboardDistancesAreExact) {
  for (uint32_t seed = 0; seed < 6; ++seed) {
    const int64_t nx = 7 + seed, ny = 5 + 2 * seed, nz = 3 + seed % 4;
    const uint32_t per_mille = seed == 5 ? 0 : (seed % 2 ? 5 : 80);
    std::vector<uint8_t> occ(size_t(nx * ny * nz));
    for (size_t b = 0; b < occ.size(); ++b) occ[b] = hash32(seed, uint32_t(b)) % 1000 < per_mille;
    const std::vector<uint8_t> d = chessboard_distances(occ, nx, ny, nz);
    for (int64_t k = 0; k < nz; ++k)
      for (int64_t j = 0; j < ny; ++j)
        for (int64_t i = 0; i < nx; ++i) {
          int64_t best = 255;
          for (int64_t c = 0; c < nz; ++c)
            for (int64_t b = 0; b < ny; ++b)
              for (int64_t a = 0; a < nx; ++a)
                if (occ[size_t((c * ny + b) * nx + a)])
                  best = std::min(best, std::max({std::abs(a - i), std::abs(b - j), std::abs(c - k)}));
          ASSERT_EQ(int64_t(d[size_t((k * ny + j) * nx + i)]), best) << seed << " at " << i << " " << j << " " << k;
        }
  }
}

TEST(Render, OccupiedSpansCoverEveryPointWithDensity) {
  const Domain bounds({-1.2f, -1.0f, -1.1f}, {2.4f, 2.1f, 2.2f}, {0.3f, 0.2f, -0.4f}, {0.1f, 0.1f, 0.1f});
  const Field x = identity();
  // Two puffs inside the bounds, and one across their faces: outside the bounds
  // nothing is known, so every span there counts as occupied.
  const Field density = max(max(Field(0.3f) - length(x - Field(Vec3(0.3f, 0.1f, -0.2f))),
                                Field(0.2f) - length(x + Field(Vec3(0.4f, 0.3f, 0.1f))) + Field(0.1f) * perlin(4)),
                            Field(0.45f) - length(x - Field(Vec3(-1.2f, -1.0f, -1.1f))));  // at a corner
  const Tape prog = compile({density});
  const EmptySpace empty(prog, bounds, 0.15f);
  EXPECT_GT(empty.empty_fraction(), 0.5);
  BatchEvaluator ev(prog);
  uint32_t seed = 3;
  auto u = [&] { return unit_float(hash32(seed++, 0x77u)); };
  int covered_points = 0;
  for (int r = 0; r < 200; ++r) {
    const Vec3 o(4 * u() - 2, 4 * u() - 2, 4 * u() - 2);
    // Half the rays aim at the corner puff, so they cross its part outside the bounds.
    const Vec3 aim = Vec3(-1.2f, -1.0f, -1.1f) + Vec3(u() - 0.5f, u() - 0.5f, u() - 0.5f) * 0.6f;
    const Vec3 d = r % 2 ? normalize(aim - o) : normalize(Vec3(u() - 0.5f, u() - 0.5f, u() - 0.5f));
    const float t0 = 0, t1 = 4;
    std::vector<EmptySpace::Span> spans;
    empty.occupied(o, d, t0, t1, spans);
    // Sorted; a span overlaps its predecessor only where they differ in kind (their
    // widening against rounding), never by more than that widening twice.
    for (size_t k = 1; k < spans.size(); ++k) {
      EXPECT_LT(spans[k - 1].begin, spans[k].begin);
      if (spans[k - 1].special == spans[k].special) EXPECT_LT(spans[k - 1].end, spans[k].begin);
      else EXPECT_LT(spans[k - 1].end - spans[k].begin, 2e-3f * 0.15f * 1.01f);
    }
    for (int q = 0; q <= 400; ++q) {
      const float t = t0 + (t1 - t0) * float(q) / 400;
      const Vec3 p = o + d * t;
      float v;
      float* out = &v;
      ev.eval(&p.x, &p.y, &p.z, 1, &out);
      if (!(v > 0)) continue;
      bool in = false;
      for (const auto& s : spans) in |= s.begin <= t && t <= s.end;
      EXPECT_TRUE(in) << "ray " << r << " t " << t;
      ++covered_points;
    }
  }
  EXPECT_GT(covered_points, 80);  // the rays do cross the puffs
}

// A hard-edged cube is bounded tightly, so the zones next to its faces are empty: the
// shadow grid must still be computed there, where lit points near the faces read it.
TEST(Render, SkippingKeepsTheShadowGridWhereItIsRead) {
  const Domain bounds({-1.5f, -1.5f, -1.5f}, {3, 3, 3}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  const Field x = identity();
  Field cube = Field(6.0f);
  // Half-size 0.79: the faces lie just inside the zones (of 3/13) that end at 0.808.
  for (int a = 0; a < 3; ++a) cube = cube * mask(Field(0.79f) - abs(component(x, a)));
  RenderInputs in;
  in.density = cube;
  Light l;
  l.direction = normalize(Vec3(-1, -0.3f, -0.2f));
  for (Sampling sampling : {Sampling::Constant, Sampling::Jittered}) {
    RenderSettings s = settings_for(bounds, 0.03f);
    s.sampling = sampling;
    s.shadows = Shadows::Grid;
    s.shadow_resolution = 18;
    const Camera cam = Camera::perspective({1.8f, 1.2f, 4}, {0, 0, 0}, {0, 1, 0}, 40, 32, 32);
    RenderStats stats;
    const Image a = render(cam, in, {l}, s, &stats);
    s.skip_empty = false;
    const Image b = render(cam, in, {l}, s);
    EXPECT_GT(stats.empty_fraction, 0.5);
    EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0) << int(sampling);
  }
}

TEST(Render, ShadowGridConvergesToTheExactMarch) {
  const Domain bounds({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  RenderInputs in;
  in.density = Field(3.0f) * clamp(Field(0.7f) - length(identity()), Field(0.0f), Field(1.0f));
  Light l;
  l.direction = normalize(Vec3(-1, -0.5f, -0.3f));
  RenderSettings s = settings_for(bounds, 0.02f);
  const Camera cam = Camera::perspective({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 40, 24, 24);
  const Image exact = render(cam, in, {l}, s);
  s.shadows = Shadows::Grid;
  double previous = 1e30;
  for (int res : {8, 16, 32, 64}) {
    s.shadow_resolution = res;
    const Image g = render(cam, in, {l}, s);
    double err = 0;
    for (size_t i = 0; i < g.rgba.size(); ++i) err += std::fabs(g.rgba[i] - exact.rgba[i]);
    EXPECT_LT(err, previous) << res;
    previous = err;
  }
}

double integrate_sphere(const Phase& p) {
  // 2 pi * integral of P sin(theta) d theta: midpoint rule in log(theta) near the
  // forward peak (theta < 0.01), uniform in theta beyond.
  double sum = 0;
  const int n = 200000;
  const double a = std::log(1e-9), b = std::log(0.01);
  for (int i = 0; i < n; ++i) {
    const double u0 = a + (b - a) * i / n, u1 = a + (b - a) * (i + 1) / n, um = 0.5 * (u0 + u1);
    const double t = std::exp(um);
    sum += p.at_angle(t) * std::sin(t) * t * (u1 - u0);
  }
  for (int i = 0; i < n; ++i) {
    const double t0 = 0.01 + (kPi - 0.01) * i / n, t1 = 0.01 + (kPi - 0.01) * (i + 1) / n, tm = 0.5 * (t0 + t1);
    sum += p.at_angle(tm) * std::sin(tm) * (t1 - t0);
  }
  return 2 * kPi * sum;
}

TEST(Phase, HenyeyGreensteinIsNormalisedWithMeanCosineG) {
  for (double g : {-0.7, 0.0, 0.3, 0.8}) {
    const Phase p = Phase::henyey_greenstein(g);
    EXPECT_NEAR(integrate_sphere(p), 1.0, 1e-4) << g;
    double mean = 0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const double mu = -1 + 2 * (i + 0.5) / n;
      mean += mu * p(mu) * 2.0 / n;
    }
    EXPECT_NEAR(2 * kPi * mean, g, 1e-4) << g;
  }
  EXPECT_EQ(Phase::isotropic()(0.3), 1.0);  // P = 1: unnormalised, as documented
}

TEST(Phase, FournierForandIsNormalisedFiniteAndContinuousAtDeltaOne) {
  for (double mu : {3.5, 4.0, 4.5}) {
    const Phase p = Phase::fournier_forand(1.1, mu);
    EXPECT_NEAR(integrate_sphere(p), 1.0, 2e-3) << mu;
    // The cosine form agrees wherever the cosine resolves the angle.
    for (double t : {0.01, 0.3, 1.5, 3.0}) EXPECT_NEAR(p(std::cos(t)), p.at_angle(t), 1e-6 * p.at_angle(t)) << t;
    // delta = 1 where sin^2(theta/2) = 3 (n-1)^2 / 4.
    const double s = 3 * 0.1 * 0.1 / 4, c = 1 - 2 * s;
    const double at = p(c), below = p(c + 1e-7), above = p(c - 1e-7);
    EXPECT_TRUE(std::isfinite(at));
    EXPECT_NEAR(at, below, 1e-4 * std::fabs(at));
    EXPECT_NEAR(at, above, 1e-4 * std::fabs(at));
  }
}

TEST(Phase, FournierForandBackscatterParameterisation) {
  const Phase p = Phase::fournier_forand_backscatter(1.1, 0.02);
  EXPECT_NEAR(p.backscatter_fraction(), 0.02, 1e-4);
  EXPECT_GT(p.mu(), 3.0);
  EXPECT_LT(p.mu(), 5.5);
}

TEST(Render, LinearSamplingConvergesFasterThanConstant) {
  // rho(s) = s^2 across the slab: optical depth 1/3 exactly (kappa = 1).
  const Domain bounds({-1, -1, 0}, {2, 2, 1}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  RenderInputs in;
  const Field depth = Field(1.0f) - component(identity(), 2);  // distance from the entry face
  in.density = depth * depth;
  const Camera cam = Camera::orthographic({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 1.0f, 4, 4);
  auto error = [&](Sampling mode, float step) {
    RenderSettings s = settings_for(bounds, step);
    s.sampling = mode;
    const double tau = -std::log(1 - double(render(cam, in, {}, s).pixel(1, 1)[3]));
    return std::fabs(tau - 1.0 / 3);
  };
  const double c1 = error(Sampling::Constant, 0.1f), c2 = error(Sampling::Constant, 0.05f);
  const double l1 = error(Sampling::Linear, 0.1f), l2 = error(Sampling::Linear, 0.05f);
  EXPECT_NEAR(c1 / c2, 2.0, 0.2);  // first order
  EXPECT_NEAR(l1 / l2, 4.0, 0.4);  // second order
  EXPECT_LT(l2, c2 / 10);
}

TEST(Render, JitteredOpticalDepthIsUnbiased) {
  const Domain bounds({-1, -1, 0}, {2, 2, 1}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  RenderInputs in;
  const Field depth = Field(1.0f) - component(identity(), 2);
  in.density = depth * depth;
  const int w = 64;
  const Camera cam = Camera::orthographic({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 1.0f, w, w);
  RenderSettings s = settings_for(bounds, 0.25f);  // coarse: constant sampling would be badly off
  s.sampling = Sampling::Jittered;
  s.samples = 1;
  const Image img = render(cam, in, {}, s);
  double mean = 0, m2 = 0;
  const int n = w * w;
  for (int i = 0; i < n; ++i) {
    const double tau = -std::log(1 - double(img.rgba[size_t(4 * i + 3)]));
    mean += tau / n;
    m2 += tau * tau / n;
  }
  const double sigma = std::sqrt(std::max(0.0, m2 - mean * mean) / n);
  EXPECT_NEAR(mean, 1.0 / 3, 4 * sigma + 1e-6);
  EXPECT_GT(sigma, 0);  // it is random
}

TEST(Render, OneAndTwoThreadsGiveIdenticalImages) {
  RenderInputs in;
  in.density =
      Field(4.0f) * clamp(Field(0.8f) - length(identity()) + Field(0.3f) * abs(perlin()), Field(0.0f), Field(1.0f));
  in.emission = Field(Vec3(0.1f, 0.05f, 0.02f));
  Light l;
  l.direction = normalize(Vec3(-1, -1, -1));
  RenderSettings s =
      settings_for(Domain({-1.2f, -1.2f, -1.2f}, {2.4f, 2.4f, 2.4f}, {0, 0, 0}, {0.1f, 0.1f, 0.1f}), 0.03f);
  s.sampling = Sampling::Jittered;
  s.shadows = Shadows::Grid;
  s.shadow_resolution = 16;
  const Camera cam = Camera::perspective({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 45, 40, 30);
  set_thread_count(1);
  const Image a = render(cam, in, {l}, s);
  set_thread_count(2);
  const Image b = render(cam, in, {l}, s);
  set_thread_count(0);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0);
}

TEST(Render, FramePathsAndBadSettings) {
  EXPECT_EQ(frame_path("cloud.%04d.exr", 7), "cloud.0007.exr");
  EXPECT_EQ(frame_path("still.png", 7), "still.png");
  RenderInputs in;
  in.density = Field(1.0f);
  RenderSettings s = settings_for(Domain({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.5f, 0.5f, 0.5f}), 0.0f);
  const Camera cam = Camera::perspective({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 45, 4, 4);
  EXPECT_THROW(render(cam, in, {}, s), Error);
  s.step = 1e-9f;
  EXPECT_THROW(render(cam, in, {}, s), Error);
  s.step = 0.1f;
  s.shadow_step = 1e-9f;
  EXPECT_THROW(render(cam, in, {}, s), Error);
  EXPECT_THROW(Camera::perspective({0, 0, 0}, {0, 0, 0}, {0, 1, 0}, 45, 4, 4), Error);
  EXPECT_THROW(Phase::henyey_greenstein(1.0), Error);
}

// A farm's strips: strips of whole 16-pixel tile rows, shared out evenly, covering the
// image once; a strip's pixels have the whole render's bits (subdivided steps, exact
// shadows from a point light: every path a pixel can take).
TEST(RenderStrips, StripsCoverTheImageOnceInWholeTileRows) {
  for (int h : {1, 16, 17, 50, 480, 1081})
    for (int n = 1; n <= std::min(7, (h + 15) / 16); ++n) {
      int next = 0;
      for (int k = 0; k < n; ++k) {
        const auto [a, b] = strip_rows(h, k, n, 16);
        EXPECT_EQ(a, next);
        EXPECT_EQ(a % 16, 0);
        EXPECT_GT(b, a);
        next = b;
      }
      EXPECT_EQ(next, h);
    }
  EXPECT_THROW(strip_rows(40, 0, 4, 16), Error);  // 3 tile rows
  EXPECT_THROW(strip_rows(40, 3, 3, 16), Error);
  EXPECT_THROW(strip_rows(40, -1, 3, 16), Error);
}

TEST(RenderStrips, EachStripHasTheWholeRendersBits) {
  const Domain bounds({-1.2f, -1.2f, -1.2f}, {2.4f, 2.4f, 2.4f}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  RenderInputs in;
  in.density =
      Field(5.0f) * mask(Field(1.0f) - length(identity()) + Field(0.3f) * compose(perlin(), Field(3.0f) * identity()));
  Light point;
  point.kind = Light::Kind::Point;
  point.position = {2, 2, 2};
  RenderSettings s = settings_for(bounds, 0.05f);
  s.sampling = Sampling::Subdivide;
  s.samples = 3;
  const Camera cam = Camera::perspective({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 40, 37, 53);
  // The march, and volpath (its random numbers are per pixel and sample, so a strip's
  // paths are the whole render's).
  for (const Integrator integrator : {Integrator::March, Integrator::VolPath}) {
    s.integrator = integrator;
    s.spp = 2;
    s.strip = 0;
    s.strips = 1;
    const Image whole = render(cam, in, {point}, s);
    int rows = 0;
    for (int k = 0; k < 3; ++k) {
      s.strip = k;
      s.strips = 3;
      const Image strip = render(cam, in, {point}, s);
      EXPECT_EQ(strip.full_height, 53);
      EXPECT_EQ(strip.y0, rows);
      ASSERT_EQ(strip.rgba.size(), size_t(strip.height) * 37 * 4);
      EXPECT_EQ(std::memcmp(strip.rgba.data(), whole.rgba.data() + size_t(strip.y0) * 37 * 4,
                            strip.rgba.size() * sizeof(float)),
                0)
          << "strip " << k << ", integrator " << int(integrator);
      rows += strip.height;
    }
    EXPECT_EQ(rows, 53);
  }
}

}  // namespace
}  // namespace felt
