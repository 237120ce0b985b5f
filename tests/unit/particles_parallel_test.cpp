// Particles on all cores: the renderer skipping the empty space between particles, and
// wisps rasterised, each giving the same bits however the work is split.
#include <gtest/gtest.h>

#include <cstring>

#include "particles/particle_field.h"
#include "particles/wisps.h"
#include "render/renderer.h"
#include "test_util.h"
#include "util/parallel.h"

namespace felt {
namespace {

// Sparse particles in wide bounds: the renderer's interval bounds skip the empty space
// between them, and the picture is the same as marching every step.
TEST(ParticleField, RendersSkippingTheEmptySpaceAroundSparseParticles) {
  ParticleSet p;
  p.positions = test::random_points(30, -0.8f, 0.8f, 31);
  p.set_scalar("radius", std::vector<float>(p.count(), 0.08f));
  p.set_scalar("density", std::vector<float>(p.count(), 20.0f));
  RenderInputs in;
  in.density = particle_field(p, "density", 0);
  in.emission = Field(Vec3(1, 1, 1));
  RenderSettings s;
  s.bounds = Domain(Vec3(-1), Vec3(2), Vec3(0), Vec3(0.05f));
  s.step = 0.01f;
  const Camera cam = Camera::perspective({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 40, 48, 48);
  RenderStats skipped, full;
  const Image a = render(cam, in, {}, s, &skipped);
  s.skip_empty = false;
  const Image b = render(cam, in, {}, s, &full);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0);
  EXPECT_GT(skipped.empty_fraction, 0.8);
  EXPECT_LT(double(skipped.samples), 0.2 * double(full.samples));
  double alpha = 0;
  for (size_t i = 3; i < a.rgba.size(); i += 4) alpha += a.rgba[i];
  EXPECT_GT(alpha, 10.0);  // the particles are in the picture
}

TEST(Wisps, SameBitsOnOneAndTwoThreads) {
  WispParams w;
  w.children = test::full_size() ? 200000 : 30000;
  w.octaves = 5, w.levy = 0.5f, w.corr = 0.5f, w.seed = 4;
  ParticleSet guides;
  guides.positions = {Vec3(0.5f), Vec3(0.4f, 0.6f, 0.5f)};
  guides.set_scalar("radius", {0.25f, 0.15f});
  const WispGenerator gen(guides, w, 0);
  const Domain d = Domain::with_cells(Vec3(0), Vec3(1), Vec3(0), {64, 64, 64});
  set_thread_count(1);
  const GridRef one = rasterize_wisps(gen, d);
  set_thread_count(2);
  const GridRef two = rasterize_wisps(gen, d);
  set_thread_count(0);
  ASSERT_EQ(one->domain().cell_count(), two->domain().cell_count());
  EXPECT_EQ(0, std::memcmp(one->data(), two->data(), size_t(d.cell_count()) * sizeof(float)));
}

}  // namespace
}  // namespace felt
