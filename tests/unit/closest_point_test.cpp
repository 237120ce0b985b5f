// geom/closest_point and attribute transfer (ch. 4.3): closest points against brute
// force, and attributes carried from a sphere to an ellipsoid through a nacelle warp,
// against the radial projection computed independently.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "geom/closest_point.h"
#include "geom/levelset_mesh.h"
#include "geom/mesh_io.h"
#include "lang/driver.h"
#include "test_util.h"

namespace felt {
namespace {

float distance2_to(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const std::array<float, 3>& w) {
  const Vec3 x = w[0] * a + w[1] * b + w[2] * c;
  return dot(x - p, x - p);
}

TEST(ClosestPoint, TriangleRegionsMatchADenseSearch) {
  const auto pts = test::random_points(400, -2, 2, 3);
  for (size_t q = 0; q + 4 <= pts.size(); q += 4) {
    const Vec3 &a = pts[q], &b = pts[q + 1], &c = pts[q + 2], &p = pts[q + 3];
    const std::array<float, 3> w = closest_on_triangle(p, a, b, c);
    EXPECT_NEAR(w[0] + w[1] + w[2], 1.0f, 1e-5f);
    for (float x : w) EXPECT_GE(x, -1e-6f);
    // Independently: the nearest of a dense barycentric lattice is no nearer.
    float best = INFINITY;
    const int n = 200;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const std::array<float, 3> l{float(n - i - j) / n, float(i) / n, float(j) / n};
        best = std::min(best, distance2_to(p, a, b, c, l));
      }
    EXPECT_LE(std::sqrt(distance2_to(p, a, b, c, w)), std::sqrt(best) + 1e-5f) << q;
  }
}

TEST(ClosestPoint, LocatorAgreesWithBruteForce) {
  const Domain d({-1.2f, -1.2f, -1.2f}, {2.4f, 2.4f, 2.4f}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  const Field wobbly = Field(1.0f) - length(identity()) + Field(0.2f) * sin(Field(3.0f) * component(identity(), 0));
  const Mesh m = levelset_to_mesh(wobbly, d);
  const TriangleLocator locator(m);
  for (const Vec3& p : test::random_points(300, -3, 3, 8)) {
    float best = INFINITY;
    for (const auto& t : m.triangles) {
      const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
      best = std::min(best, distance2_to(p, a, b, c, closest_on_triangle(p, a, b, c)));
    }
    EXPECT_FLOAT_EQ(locator.closest(p).distance2, best);
  }
}

class AttributeTransfer : public test::ScratchTest {};

TEST_F(AttributeTransfer, SphereCoordinatesReachTheEllipsoidAlongTheWarp) {
  const std::string script = R"(
param string dir = ".";
float pi = 3.14159265;
vectorfield p = identity();
scalarfield ball = sphere((0, 0, 0), 1);
shape reference = ls2shape(ball);
reference = setattribute(reference, "u", atan2(p[2], p[0]) / (2 * pi) + 0.5);
reference = setattribute(reference, "v", 0.5 + 0.5 * p[1]);
scalarfield egg = 1 - sqrt(p[0] * p[0] / 2.25 + p[1] * p[1] / 0.64 + p[2] * p[2]);
shape object = ls2shape(egg);
shape textured = transferattribute(object, reference, nacelle(egg, ball, 1));
writeshape(textured, dir + "/egg.ply");
writeshape(textured, dir + "/egg.obj");
)";
  lang::ScriptOptions o;
  o.overrides["dir"] = dir_.string();
  std::ostringstream out, err;
  ASSERT_EQ(lang::run_script_text("transfer.felt", script, o, out, err), 0) << err.str();
  const Mesh egg = read_mesh(at("egg.ply"));
  ASSERT_TRUE(egg.attributes.count("u") && egg.attributes.count("v"));
  // On the egg's surface one nacelle step onto a sphere is the radial projection.
  int checked = 0;
  for (size_t i = 0; i < egg.vertices.size(); ++i) {
    const Vec3 x = egg.vertices[i];
    const Vec3 q = x / std::sqrt(dot(x, x));
    EXPECT_NEAR(egg.attributes.at("v")[i], 0.5f + 0.5f * q.y, 2e-3f) << i;
    if (q.x > -0.2f || std::fabs(q.z) > 0.2f) {  // away from the u seam at atan2's cut
      const float u = std::atan2(q.z, q.x) / (2 * 3.14159265f) + 0.5f;
      if (std::fabs(q.y) < 0.95f) {  // and the poles, where u turns fast
        EXPECT_NEAR(egg.attributes.at("u")[i], u, 5e-3f) << i;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
  // The .obj carries them as texture coordinates, one per vertex, faces v/vt.
  std::ifstream obj(at("egg.obj"));
  std::string line;
  size_t vt = 0, textured_faces = 0;
  while (std::getline(obj, line)) {
    vt += line.rfind("vt ", 0) == 0;
    textured_faces += line.rfind("f ", 0) == 0 && line.find('/') != std::string::npos;
  }
  EXPECT_EQ(vt, egg.vertices.size());
  EXPECT_EQ(textured_faces, egg.triangles.size());
}

}  // namespace
}  // namespace felt
