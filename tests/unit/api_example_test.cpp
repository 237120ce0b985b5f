// The C++ example of the README, compiled and checked, so the README stays true.
#include <gtest/gtest.h>

#include <cstdio>

#include "felt/felt.h"
#include "test_paths.h"

namespace felt {
namespace {

TEST(ReadmeExample, RunsAndComputesWhatItSays) {
  Field r = sqrt(identity() * identity());
  Field normal = grad(r);
  Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  Cache rCache(d, FieldType::Scalar);
  rCache.write(r);
  Field rSampled = rCache.read();
  Field normalSampled = grad(rSampled);

  const Vec3 p(0.3f, -0.2f, 0.5f);
  const Vec3 n = evaluate(normal, p).vector(), ns = evaluate(normalSampled, p).vector();
  const Vec3 exact = normalize(p);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(n[i], exact[i], 1e-6f);   // grad(r) is exact
    EXPECT_NEAR(ns[i], exact[i], 0.05f);  // the interpolant's derivative is close
  }

  Field rho = Field(1.0f) - length(identity());
  Field u = noisy_velocity(perlin(), {0.3f, 0.1f, 0.7f}, {1.1f, 0.4f, 0.2f});
  for (int i = 0; i < 1000; ++i) rho = advect(rho, u, Field(0.01f));
  FieldValue v = evaluate(rho, {0.2f, 0.1f, 0.0f});
  EXPECT_LT(v.scalar(), 1.0f);
  EXPECT_GT(v.scalar(), -1.0f);
  Tape prog = compile({rho, grad(rho)});
  EXPECT_EQ(prog.output_count(), 4u);
  const std::string path = std::string(FELT_TEST_TMPDIR) + "/rho.vdb";
  write_vdb(path, {{"density", sample_to_grid(rho, d)}});
  EXPECT_EQ(vdb_grid_names(path), std::vector<std::string>{"density"});
}

}  // namespace
}  // namespace felt
