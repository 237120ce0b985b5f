// geom/: meshes, OBJ/PLY files, mesh <-> level set.
#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <fstream>
#include <map>

#include "field/evaluate.h"
#include "geom/levelset_mesh.h"
#include "geom/mesh_io.h"
#include "grid/cache.h"
#include "test_util.h"
#include "util/error.h"

namespace felt {
namespace {

using test::kPi;

std::string tmp(const std::string& name) { return std::string(FELT_TEST_TMPDIR) + "/" + name; }

// A subdivided icosahedron projected on a sphere: closed, outward counter-clockwise.
Mesh icosphere(const Vec3& c, float r, int levels) {
  const float t = (1 + std::sqrt(5.0f)) / 2;
  Mesh m;
  for (const Vec3& v :
       {Vec3(-1, t, 0), Vec3(1, t, 0), Vec3(-1, -t, 0), Vec3(1, -t, 0), Vec3(0, -1, t), Vec3(0, 1, t), Vec3(0, -1, -t),
        Vec3(0, 1, -t), Vec3(t, 0, -1), Vec3(t, 0, 1), Vec3(-t, 0, -1), Vec3(-t, 0, 1)})
    m.vertices.push_back(normalize(v));
  m.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto middle = [&](uint32_t a, uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.vertices.push_back(normalize(m.vertices[a] + m.vertices[b]));
      return mid[key] = uint32_t(m.vertices.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> next;
    for (const auto& f : m.triangles) {
      const uint32_t a = middle(f[0], f[1]), b = middle(f[1], f[2]), cc = middle(f[2], f[0]);
      next.push_back({f[0], a, cc});
      next.push_back({f[1], b, a});
      next.push_back({f[2], cc, b});
      next.push_back({a, b, cc});
    }
    m.triangles = next;
  }
  for (Vec3& v : m.vertices) v = c + v * r;
  return m;
}

TEST(Mesh, IcosphereMeasures) {
  const Mesh m = icosphere({0, 0, 0}, 1, 4);
  EXPECT_TRUE(m.is_closed());
  EXPECT_NEAR(m.area(), 4 * kPi, 0.01 * 4 * kPi);
  EXPECT_NEAR(m.volume(), 4 * kPi / 3, 0.01 * 4 * kPi / 3);
}

TEST(MeshIo, ObjAndPlyRoundTrip) {
  Mesh m = icosphere({0.5f, -0.25f, 1}, 0.7f, 2);
  std::vector<float> attr;
  for (size_t i = 0; i < m.vertices.size(); ++i) attr.push_back(float(i) * 0.5f);
  m.attributes["billow"] = attr;
  write_mesh(tmp("sphere.obj"), m);
  write_mesh(tmp("sphere.ply"), m);
  for (const char* name : {"sphere.obj", "sphere.ply"}) {
    const Mesh back = read_mesh(tmp(name));
    ASSERT_EQ(back.vertices.size(), m.vertices.size()) << name;
    ASSERT_EQ(back.triangles, m.triangles) << name;
    for (size_t i = 0; i < m.vertices.size(); ++i) EXPECT_EQ(back.vertices[i], m.vertices[i]) << name;
  }
  EXPECT_EQ(read_mesh(tmp("sphere.ply")).attributes.at("billow"), attr);
}

TEST(MeshIo, ReadsPolygonsNegativeIndicesAndAsciiPly) {
  {
    std::ofstream f(tmp("quad.obj"));
    f << "# a quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1 -1/1\n";
  }
  const Mesh q = read_mesh(tmp("quad.obj"));
  ASSERT_EQ(q.triangles.size(), 2u);
  EXPECT_NEAR(q.area(), 1.0, 1e-6);
  {
    std::ofstream f(tmp("tri.ply"));
    f << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "property float heat\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0 1\n2 0 0 2\n0 2 0 3\n3 0 1 2\n";
  }
  const Mesh t = read_mesh(tmp("tri.ply"));
  EXPECT_NEAR(t.area(), 2.0, 1e-6);
  EXPECT_EQ(t.attributes.at("heat"), (std::vector<float>{1, 2, 3}));
}

TEST(MeshIo, BadFilesNameTheFileAndLine) {
  {
    std::ofstream f(tmp("bad.obj"));
    f << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n";
  }
  try {
    read_mesh(tmp("bad.obj"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.obj:4: face index 7 does not name one of the 3 vertices"),
              std::string::npos)
        << e.what();
  }
  {
    std::ofstream f(tmp("bad2.obj"));
    f << "v 0 0\n";
  }
  EXPECT_THROW(read_mesh(tmp("bad2.obj")), Error);
  {
    std::ofstream f(tmp("trunc.ply"));
    f << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n";
    f.write("\0\0\0\0", 4);
  }
  EXPECT_THROW(read_mesh(tmp("trunc.ply")), Error);
  EXPECT_THROW(read_mesh(tmp("missing.obj")), Error);
  EXPECT_THROW(read_mesh(tmp("mesh.stl")), Error);
}

// A coordinate beyond float range (OBJ text) or NaN/infinite (binary PLY) is refused,
// naming the vertex: it would give NaN areas and an all-outside level set.
TEST(MeshIo, NonFiniteVerticesAreRefusedByName) {
  auto message = [](const std::string& path) {
    try {
      read_mesh(path);
    } catch (const Error& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  {
    std::ofstream f(tmp("huge.obj"));
    f << "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n";
  }
  EXPECT_NE(message(tmp("huge.obj")).find("huge.obj:2: vertex 2 has a coordinate that is not a finite float"),
            std::string::npos)
      << message(tmp("huge.obj"));
  {
    std::ofstream f(tmp("nan.ply"), std::ios::binary);
    f << "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n";
    const float v[6] = {0, 0, 0, 1, std::numeric_limits<float>::quiet_NaN(), 0};
    f.write(reinterpret_cast<const char*>(v), sizeof v);
  }
  EXPECT_NE(message(tmp("nan.ply")).find("nan.ply: vertex 1 has a coordinate that is not a finite float"),
            std::string::npos)
      << message(tmp("nan.ply"));
}

TEST(LevelsetMesh, SphereMeshGivesTheSignedDistance) {
  const Vec3 c(0.1f, -0.2f, 0.05f);
  const float R = 0.6f;
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.025f, 0.025f, 0.025f});
  const GridRef ls = mesh_to_levelset(icosphere(c, R, 5), d, 3);
  const float h = d.cell_size().x;
  test::Probe p(grid_field(ls));
  int near = 0;
  for (const Vec3& q : test::random_points(400, -0.9f, 0.9f, 31)) {
    const float exact = R - length(q - c);
    const float got = p.s(q);
    if (std::fabs(exact) < 2 * h) {
      EXPECT_NEAR(got, exact, h) << q.x << " " << q.y << " " << q.z;
      ++near;
    } else {
      EXPECT_EQ(got > 0, exact > 0) << "sign at " << q.x << " " << q.y << " " << q.z;  // inside positive
    }
  }
  EXPECT_GT(near, 10);
  EXPECT_LT(p.s({5, 5, 5}), 0);  // outside the domain is outside
}

TEST(LevelsetMesh, NarrowBandsComeOutSparse) {
  // OpenVDB's narrow band maps to bricks directly: on 400^3 cells a band of 3 cells
  // around a sphere meets a small part of the bricks, and only those are stored.
  const Vec3 c(0.1f, -0.2f, 0.05f);
  const float R = 0.6f, h = test::full_size() ? 0.005f : 0.01f;
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {h, h, h});
  const GridRef ls = mesh_to_levelset(icosphere(c, R, 5), d, 3);
  ASSERT_TRUE(ls->sparse()) << ls->describe_storage();
  EXPECT_LT(ls->storage_bytes(), 0.15 * double(d.cell_count()) * sizeof(float));
  EXPECT_NEAR(ls->background(), -3 * h, 1e-6f);
  test::Probe p(grid_field(ls));
  int near = 0;
  for (const Vec3& q : test::random_points(2000, -0.9f, 0.9f, 32)) {
    const float exact = R - length(q - c);
    const float got = p.s(q);
    if (std::fabs(exact) < 2 * h) {
      // The icosphere's facets lie inside the sphere by up to R (1 - cos(edge / 2)).
      EXPECT_NEAR(got, exact, 1.5f * h) << q.x << " " << q.y << " " << q.z;
      ++near;
    } else if (std::fabs(exact) > 4 * h) {
      EXPECT_NEAR(got, exact > 0 ? 3 * h : -3 * h, 1e-6f) << "clamped band at " << q.x << " " << q.y << " " << q.z;
    }
  }
  EXPECT_GT(near, 3);
}

TEST(LevelsetMesh, SphereLevelSetMeshesClosedWithTheRightAreaAndVolume) {
  const float R = 0.7f;
  const Field ls = Field(R) - length(identity() - Field(Vec3(0.05f, 0, -0.1f)));
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.02f, 0.02f, 0.02f});
  const Mesh m = levelset_to_mesh(ls, d);
  EXPECT_TRUE(m.is_closed());
  EXPECT_NEAR(m.area(), 4 * kPi * R * R, 0.02 * 4 * kPi * R * R);
  EXPECT_NEAR(m.volume(), 4 * kPi * R * R * R / 3, 0.02 * 4 * kPi * R * R * R / 3);  // positive: faces point out
}

TEST(LevelsetMesh, RoundTripKeepsVolume) {
  const Mesh sphere = icosphere({0, 0, 0}, 0.6f, 4);
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.02f, 0.02f, 0.02f});
  const Mesh back = levelset_to_mesh(grid_field(mesh_to_levelset(sphere, d)), d);
  EXPECT_NEAR(back.volume(), sphere.volume(), 0.02 * sphere.volume());
  EXPECT_THROW(mesh_to_levelset(Mesh(), d), Error);
}

}  // namespace
}  // namespace felt

namespace felt {
namespace {

TEST(LevelsetMesh, BunnyRoundTripKeepsItsVolume) {
  const Mesh bunny = read_mesh(std::string(FELT_SOURCE_DIR) + "/data/bunny.obj");
  ASSERT_EQ(bunny.vertices.size(), 1839u);
  EXPECT_TRUE(bunny.is_closed());
  Vec3 lo(1e30f), hi(-1e30f);
  for (const Vec3& v : bunny.vertices)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], v[a]);
      hi[a] = std::max(hi[a], v[a]);
    }
  const float h = length(hi - lo) / 120;
  const Vec3 margin(4 * h);
  const Domain d(lo - margin, hi - lo + 2.0f * margin, {0, 0, 0}, {h, h, h});
  const Mesh back = levelset_to_mesh(grid_field(mesh_to_levelset(bunny, d)), d);
  EXPECT_TRUE(back.is_closed());
  EXPECT_NEAR(back.volume(), bunny.volume(), 0.02 * bunny.volume());
}

}  // namespace
}  // namespace felt

#include "geom/splat.h"

namespace felt {
namespace {

TEST(Splat, WeightedAverageOfAttributeSpheres) {
  Mesh m;
  m.vertices = {Vec3(-0.5f, 0, 0), Vec3(0.5f, 0, 0)};
  m.attributes["billow"] = {1.0f, 3.0f};
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.05f, 0.05f, 0.05f});
  const GridRef g = splat_attribute(m, "billow", d, 0.6f, -1.0f);
  test::Probe p(grid_field(g));
  EXPECT_NEAR(p.s({-0.5f, 0, 0}), 1.0f, 0.05f);  // one sphere dominates at its centre
  EXPECT_NEAR(p.s({0.5f, 0, 0}), 3.0f, 0.05f);
  EXPECT_NEAR(p.s({0, 0, 0}), 2.0f, 1e-4f);  // equidistant: the plain average
  EXPECT_EQ(p.s({0, 0.9f, 0}), -1.0f);       // no sphere: the fallback
  EXPECT_THROW(splat_attribute(m, "nope", d, 0.5f), Error);
}

}  // namespace
}  // namespace felt
