// The denoiser (render/denoise.h): it leaves noiseless pixels alone, keeps edges the
// AOVs show, and brings a few-sample render nearer a many-sample reference of the same
// scene than the noisy image is; it refuses images without AOVs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "math/hash_rng.h"
#include "render/denoise.h"
#include "render/renderer.h"
#include "util/error.h"
#include "util/parallel.h"

namespace felt {
namespace {

// An image with volpath's layers: RGBA and albedo from f(x, y), variance v, depth 2.
template <class F>
Image synthetic(int W, int H, float v, F f) {
  Image img;
  img.width = W, img.height = H;
  img.rgba.assign(size_t(W * H * 4), 0.0f);
  img.add_layer("albedo", {"R", "G", "B"});
  img.add_layer("depth", {"Z"});
  img.add_layer("variance", {"R", "G", "B", "A"});
  ImageLayer &albedo = img.layers[0], &depth = img.layers[1], &variance = img.layers[2];
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t p = size_t(y * W + x);
      f(x, y, &img.rgba[4 * p], albedo.at(p));
      depth.at(p)[0] = 2;
      for (int c = 0; c < 3; ++c) variance.at(p)[c] = v;
    }
  return img;
}

float noise(int x, int y, int c) { return unit_float(hash32(uint32_t(x), uint32_t(y), uint32_t(c))) - 0.5f; }

TEST(Denoise, LeavesNoiselessPixelsAndFlatImagesAsTheyAre) {
  auto ramp = [](int x, int y, float* rgba, float* albedo) {
    for (int c = 0; c < 3; ++c) rgba[c] = 0.01f * float(x * 3 + y + c), albedo[c] = 0.5f;
    rgba[3] = 1;
  };
  Image img = synthetic(20, 12, 0.0f, ramp);
  const std::vector<float> before = img.rgba;
  denoise(img);
  EXPECT_EQ(img.rgba, before);  // no variance anywhere: nothing to smooth
  ASSERT_NE(img.layer("noisy"), nullptr);
  EXPECT_EQ(img.layer("noisy")->values, before);
  // A flat image with variance: every weighted mean of equal values is that value.
  Image flat = synthetic(20, 12, 0.01f, [](int, int, float* rgba, float* albedo) {
    for (int c = 0; c < 3; ++c) rgba[c] = 0.3f, albedo[c] = 0.7f;
    rgba[3] = 0.8f;
  });
  denoise(flat);
  for (size_t i = 0; i < flat.rgba.size(); ++i) EXPECT_NEAR(flat.rgba[i], i % 4 == 3 ? 0.8f : 0.3f, 1e-6f) << i;
}

TEST(Denoise, KeepsTheEdgesItsAlbedoShows) {
  // Two media side by side, each noisy about its own value: the filter smooths each
  // without mixing them across their edge at x = 16.
  const float sd = 0.05f;
  Image img = synthetic(32, 16, sd * sd, [&](int x, int y, float* rgba, float* albedo) {
    const float v = x < 16 ? 0.2f : 0.8f;
    for (int c = 0; c < 3; ++c) rgba[c] = v + 2 * sd * noise(x, y, c) * 1.7f, albedo[c] = v;
    rgba[3] = 1;
  });
  denoise(img);
  double err_noisy = 0, err = 0;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x) {
      const float want = x < 16 ? 0.2f : 0.8f;
      const float got = img.rgba[4 * size_t(y * 32 + x)], was = img.layer("noisy")->values[4 * size_t(y * 32 + x)];
      if (x == 15 || x == 16) {  // beside the edge
        EXPECT_NEAR(got, want, 0.03f) << x << ", " << y;
      }
      err += double(got - want) * double(got - want);
      err_noisy += double(was - want) * double(was - want);
    }
  EXPECT_LT(err, err_noisy / 9) << "the noise's power falls ninefold at least";
}

TEST(Denoise, BringsAFewSampleRenderNearerTheReference) {
  RenderInputs in;
  const Field x = identity();
  in.density =
      Field(6.0f) * clamp(Field(5.0f) * (Field(0.3f) - length(x)) + Field(0.2f) * sin(Field(12.0f) * component(x, 1)),
                          Field(0.0f), Field(1.0f));
  in.scattering = Field(Vec3(0.95f, 0.9f, 0.8f));
  Light sun;
  sun.direction = normalize(Vec3(-1, -0.8f, -0.6f));
  const Domain bounds({-0.4f, -0.4f, -0.4f}, {0.8f, 0.8f, 0.8f}, {0, 0, 0}, {0.05f, 0.05f, 0.05f});
  const Camera cam = Camera::perspective({0, 0, 1.8f}, {0, 0, 0}, {0, 1, 0}, 30, 48, 32);
  RenderSettings s;
  s.integrator = Integrator::VolPath;
  s.bounds = bounds;
  s.sky = Environment::constant(Vec3(0.1f, 0.15f, 0.25f));
  s.spp = 512;
  s.seed = 1;
  const Image reference = render(cam, in, {sun}, s);
  s.spp = 8;
  s.seed = 2;
  s.denoise = true;
  const Image img = render(cam, in, {sun}, s);
  // The squared error falls threefold (measured: docs/rendering.md): as many as 24
  // samples would give, from 8.
  double noisy = 0, denoised = 0;
  for (size_t i = 0; i < img.rgba.size(); ++i) {
    noisy += std::pow(double(img.layer("noisy")->values[i]) - reference.rgba[i], 2);
    denoised += std::pow(double(img.rgba[i]) - reference.rgba[i], 2);
  }
  EXPECT_LT(denoised, noisy / 2.5) << "RMSE " << std::sqrt(noisy / double(img.rgba.size())) << " -> "
                                   << std::sqrt(denoised / double(img.rgba.size()));
  // The same bits on any thread count.
  set_thread_count(1);
  const Image one = render(cam, in, {sun}, s);
  set_thread_count(0);
  EXPECT_EQ(one.rgba, img.rgba);
}

TEST(Denoise, NeedsVolpathsLayersAndWaitsForTheWholeImage) {
  Image plain;
  plain.width = 2, plain.height = 2;
  plain.rgba.assign(16, 0.5f);
  EXPECT_THROW(denoise(plain), Error);
  RenderInputs in;
  in.density = Field(1.0f);
  RenderSettings s;
  s.bounds = Domain({-0.2f, -0.2f, -0.2f}, {0.4f, 0.4f, 0.4f}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  s.denoise = true;
  const Camera cam = Camera::perspective({0, 0, 2}, {0, 0, 0}, {0, 1, 0}, 30, 4, 32);
  EXPECT_THROW(render(cam, in, {}, s), Error);  // the march
  s.integrator = Integrator::VolPath;
  // A strip is left noisy, marked for felt assemble to denoise the joined image
  // (cli.strips checks that this gives the whole render's file).
  s.strips = 2;
  const Image strip = render(cam, in, {}, s);
  EXPECT_TRUE(strip.denoise_after_assembly);
  EXPECT_EQ(strip.layer("noisy"), nullptr);
  s.strips = 1;
  const Image whole = render(cam, in, {}, s);
  EXPECT_FALSE(whole.denoise_after_assembly);
  EXPECT_NE(whole.layer("noisy"), nullptr);
}

}  // namespace
}  // namespace felt
