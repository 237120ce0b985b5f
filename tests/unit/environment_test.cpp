// The environment of volpath (render/environment.h): its radiance where the convention
// puts it, its draws against their stated density, and its integral by importance
// sampling against quadrature over the sphere; bad maps are clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "math/hash_rng.h"
#include "render/environment.h"
#include "render/image.h"
#include "test_util.h"
#include "util/error.h"

namespace felt {
namespace {

constexpr double kPi = 3.14159265358979323846;

class EnvironmentTest : public test::ScratchTest {
 protected:
  // A W x H map: a dim blue sky brighter toward the top, and a small hot "sun" around
  // the column a quarter right of centre (+x), a little above the horizon.
  std::string sunny_map(int W = 64, int H = 32) {
    Image img;
    img.width = W, img.height = H;
    img.rgba.assign(size_t(W * H * 4), 0.0f);
    for (int j = 0; j < H; ++j)
      for (int i = 0; i < W; ++i) {
        float* p = img.pixel(i, j);
        const float up = 1 - float(j) / float(H);
        p[0] = 0.1f * up, p[1] = 0.2f * up, p[2] = 0.5f * up, p[3] = 1;
        if (std::abs(i - 3 * W / 4) <= 1 && std::abs(j - H / 2 + 3) <= 1) p[0] = 400, p[1] = 380, p[2] = 300;
      }
    const std::string path = at("sky.exr");
    const float black[3] = {0, 0, 0};
    write_image(path, img, black);
    return path;
  }
};

// Quadrature of f over the sphere: the midpoint rule in (theta, phi), theta from +y.
template <class F>
double sphere_integral(F f, int n = 512) {
  double sum = 0;
  for (int a = 0; a < n; ++a) {
    const double theta = kPi * (a + 0.5) / n;
    for (int b = 0; b < 2 * n; ++b) {
      const double phi = 2 * kPi * (b + 0.5) / (2 * n);
      sum += std::sin(theta) * f(Vec3(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                                      float(std::sin(theta) * std::sin(phi))));
    }
  }
  return sum * (kPi / n) * (2 * kPi / (2 * n));
}

// The direction of map coordinates (u, v) by the convention of render/environment.h.
Vec3 map_direction(double u, double v) {
  const double phi = (u - 0.5) * 2 * kPi, theta = v * kPi;
  return Vec3(float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)), float(-std::sin(theta) * std::cos(phi)));
}

double luminance(const Vec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

// E[L / pdf] over many draws, against the integral of L by quadrature: the draws have
// the density they state.
void expect_sampled_integral(const Environment& env, double rel) {
  constexpr int kDraws = 1 << 18;
  double sum = 0, sum2 = 0;
  int zero = 0;
  for (int i = 0; i < kDraws; ++i) {
    const Environment::Sample s = env.sample(unit_float(hash32(7, uint32_t(i))), unit_float(hash32(8, uint32_t(i))));
    if (!(s.pdf > 0)) {
      ++zero;
      continue;
    }
    ASSERT_NEAR(length(s.direction), 1.0f, 1e-5f);
    const double v = luminance(s.radiance) / double(s.pdf);
    sum += v, sum2 += v * v;
  }
  EXPECT_LT(zero, 4);
  const double mean = sum / kDraws, error = std::sqrt((sum2 / kDraws - mean * mean) / kDraws);
  const double want = sphere_integral([&](const Vec3& d) { return luminance(env.radiance(d)); }, 1024);
  EXPECT_NEAR(mean, want, std::max(3 * error, rel * want)) << "error " << error;
  // The draws' density integrates to 1 over the sphere.
  EXPECT_NEAR(sphere_integral([&](const Vec3& d) { return double(env.pdf(d)); }, 1024), 1.0, 0.01);
}

TEST_F(EnvironmentTest, ConstantAndGradientSkiesHaveTheirColoursAndIntegrals) {
  const Environment black;
  EXPECT_TRUE(black.black());
  EXPECT_EQ(black.sample(0.3f, 0.6f).pdf, 0.0f);
  const Environment c = Environment::constant(Vec3(0.5f, 1, 2));
  EXPECT_TRUE(c.uniform());
  EXPECT_EQ(c.radiance(Vec3(0, -1, 0)).z, 2.0f);
  expect_sampled_integral(c, 1e-3);
  EXPECT_TRUE(Environment::constant(Vec3(0, 0, 0)).black());

  const Vec3 zenith(0.2f, 0.4f, 1.0f), horizon(1, 0.9f, 0.8f), ground(0.1f, 0.1f, 0.05f);
  const Environment g = Environment::gradient(zenith, horizon, ground);
  EXPECT_FALSE(g.uniform());
  EXPECT_EQ(g.radiance(Vec3(0, 1, 0)).z, zenith.z);
  EXPECT_EQ(g.radiance(Vec3(1, 0, 0)).y, horizon.y);
  EXPECT_EQ(g.radiance(Vec3(0, -1, 0)).x, ground.x);
  // The integral of a radiance linear in y over each hemisphere: 2 pi h + pi (z - h) above.
  const double h = luminance(horizon), z = luminance(zenith), gr = luminance(ground);
  const double exact = 4 * kPi * h + kPi * (z - h) + kPi * (gr - h);
  EXPECT_NEAR(sphere_integral([&](const Vec3& d) { return luminance(g.radiance(d)); }), exact, 1e-4 * exact);
  expect_sampled_integral(g, 2e-3);
  EXPECT_THROW(Environment::constant(Vec3(-1, 0, 0)), Error);
  EXPECT_THROW(Environment::gradient(zenith, Vec3(0, NAN, 0), ground), Error);
}

TEST_F(EnvironmentTest, MapsFollowTheirConventionAndAreImportanceSampled) {
  const std::string path = sunny_map();
  const Environment env = Environment::latlong(path);
  // The sun is a quarter of the width right of centre (toward +x), a little above the
  // horizon: pixel (48, 13) of 64 x 32, its centre.
  const Vec3 sun = map_direction(48.5 / 64, 13.5 / 32);
  EXPECT_GT(sun.x, 0.95f);
  EXPECT_GT(sun.y, 0.1f);
  EXPECT_EQ(env.radiance(sun).x, 400.0f);
  EXPECT_LT(env.radiance(Vec3(-sun.x, sun.y, sun.z)).x, 1.0f);
  EXPECT_NEAR(env.radiance(Vec3(0, 1, 0)).z, 0.5f, 1e-6f);        // the top row
  EXPECT_NEAR(env.radiance(Vec3(0, -1, 0)).z, 0.5f / 32, 1e-6f);  // the bottom row
  // Turned 90 degrees counter-clockwise seen from above, +x goes to -z.
  const Environment turned = Environment::latlong(path, 2, 90);
  EXPECT_NEAR(turned.radiance(Vec3(sun.z, sun.y, -sun.x)).x, 800.0f, 0.01f);
  // Most draws land on the sun, as its share of the light says, and the estimate of the
  // whole sky's light is right.
  int on_sun = 0;
  for (int i = 0; i < 4096; ++i)
    on_sun +=
        dot(env.sample(unit_float(hash32(1, uint32_t(i))), unit_float(hash32(2, uint32_t(i)))).direction, sun) > 0.95f;
  EXPECT_GT(on_sun, 3000);
  expect_sampled_integral(env, 5e-3);
}

TEST_F(EnvironmentTest, BadMapsAreClearErrors) {
  auto message = [](auto f) {
    try {
      f();
    } catch (const Error& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  EXPECT_NE(message([&] { Environment::latlong(at("none.exr")); }).find("cannot read"), std::string::npos);
  { std::ofstream(at("junk.exr")) << "not an exr at all"; }
  EXPECT_NE(message([&] { Environment::latlong(at("junk.exr")); }).find("sky map"), std::string::npos);
  Image img;
  img.width = 4, img.height = 2;
  img.rgba.assign(32, 1.0f);
  img.rgba[5] = -3;
  const float black[3] = {0, 0, 0};
  write_image(at("negative.exr"), img, black);
  EXPECT_NE(message([&] { Environment::latlong(at("negative.exr")); }).find("negative"), std::string::npos);
  img.rgba[5] = 1;
  write_image(at("fine.exr"), img, black);
  EXPECT_NE(message([&] { Environment::latlong(at("fine.exr"), -1); }).find("strength"), std::string::npos);
  EXPECT_NE(message([&] { Environment::latlong(at("fine.exr"), 1, NAN); }).find("rotation"), std::string::npos);
  EXPECT_EQ(message([&] { Environment::latlong(at("fine.exr")); }), "no error");
}

}  // namespace
}  // namespace felt
