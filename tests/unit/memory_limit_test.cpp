// The memory guard: where its limit comes from, and the allocations it stops before
// they are made (images, meshes, level-set bands, strings).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "geom/levelset_mesh.h"
#include "geom/mesh_io.h"
#include "lang/driver.h"
#include "test_util.h"
#include "util/error.h"
#include "util/memory_limit.h"

namespace felt {
namespace {

class MemoryLimit : public test::ScratchTest {
 protected:
  void TearDown() override {
    set_memory_limit_bytes(0);
    ScratchTest::TearDown();
  }
  void write(const std::string& name, const std::string& text) {
    std::filesystem::create_directories(std::filesystem::path(at(name)).parent_path());
    std::ofstream(at(name), std::ios::binary) << text;
  }
  std::string run(const std::string& script, const lang::ScriptOptions& options = {}) {
    std::ostringstream out, err;
    EXPECT_EQ(lang::run_script_text(at("guard.felt"), script, options, out, err), 1) << out.str();
    return err.str();
  }
};

// The message of the felt::Error `f` throws, or "" if it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) { return e.what(); }
  return "";
}

TEST_F(MemoryLimit, CgroupV2TakesTheTightestAncestor) {
  write("cg/memory.max", "max\n");
  write("cg/jobs/memory.max", "2147483648\n");
  write("cg/jobs/task7/memory.max", "max\n");
  EXPECT_EQ(cgroup_memory_limit(at("cg"), "0::/jobs/task7\n"), 2147483648u);
  EXPECT_EQ(cgroup_memory_limit(at("cg"), "0::/\n"), 0u) << "'max' everywhere is no limit";
}

TEST_F(MemoryLimit, CgroupV1ReadsTheMemoryController) {
  write("cg/memory/memory.limit_in_bytes", "9223372036854771712\n");  // v1's "unlimited"
  write("cg/memory/batch/memory.limit_in_bytes", "1073741824\n");
  write("cg/cpu/batch/memory.limit_in_bytes", "1\n");  // another controller: ignored
  EXPECT_EQ(cgroup_memory_limit(at("cg"), "4:cpu,cpuacct:/batch\n3:memory:/batch\n"), 1073741824u);
  EXPECT_EQ(cgroup_memory_limit(at("cg"), "3:memory:/\n"), 0u);
  EXPECT_EQ(cgroup_memory_limit(at("cg"), "garbage\n\n1:memory\n"), 0u);
}

TEST_F(MemoryLimit, ChecksNameWhatAndHowMuch) {
  set_memory_limit_bytes(uint64_t(1) << 30);
  EXPECT_NO_THROW(check_allocation(double(1 << 29), "half"));
  try {
    check_allocation(3.0 * double(1 << 30), "a big thing");
    FAIL() << "3 GiB passed a 1 GiB limit";
  } catch (const Error& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "a big thing needs 3.00 GiB, more than the memory limit of 1.00 GiB (set FELT_MEMORY_LIMIT to change it)");
  }
  EXPECT_EQ(format_bytes(1e30), "8.7e+11 EiB");
}

TEST_F(MemoryLimit, HugeImageIsRefusedBeforeAnyWork) {
  set_memory_limit_bytes(uint64_t(1) << 30);
  lang::ScriptOptions options;
  options.render.width = options.render.height = 65536;
  options.render.output = at("huge.exr");
  const std::string err =
      run("camera cam((0, 0, 4), (0, 0, 0), (0, 1, 0), 40, 64, 48);\n"
          "render(\"x.exr\", cam, scalarfield(1), domain((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.5));\n",
          options);
  EXPECT_NE(err.find(":2:1: error: a 65536x65536 image needs 80.00 GiB, more than the memory limit"), std::string::npos)
      << err;
  EXPECT_FALSE(std::filesystem::exists(at("huge.exr")));
}

TEST_F(MemoryLimit, PlyCountsAreBelievedOnlyAsFarAsTheFileHoldsThem) {
  write("short.ply", "ply\nformat ascii 1.0\nelement vertex 400000000\nproperty float x\nproperty float y\n"
                     "property float z\nend_header\n0 0 0\n");
  try {
    read_mesh(at("short.ply"));
    FAIL() << "4e8 vertices from 6 bytes";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the header promises 2400000000 bytes or more of elements, but 6 follow it"),
              std::string::npos)
        << e.what();
  }
  // A binary face list of 10^9 entries in a few bytes: refused from the counts alone.
  write("faces.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1000000000\nproperty list uchar int vertex_indices\nend_header\n\3");
  EXPECT_THROW(read_mesh(at("faces.ply")), Error);
  // A vertex element without coordinates made zero vertices silently.
  write("nocoords.ply", "ply\nformat ascii 1.0\nelement vertex 400000000\nend_header\n");
  const std::string nocoords = error_of([&] { read_mesh(at("nocoords.ply")); });
  EXPECT_NE(nocoords.find("the vertex element has no property 'x'"), std::string::npos) << nocoords;
}

TEST_F(MemoryLimit, LevelSetBandOfAVastTriangleIsRefusedAtOnce) {
  Mesh tet;
  tet.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 3e38f}, {0, 0, 1}};
  tet.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.01f, 0.01f, 0.01f});
  const std::string why = error_of([&] { mesh_to_levelset(tet, d, 3); });
  EXPECT_NE(why.find("meshlevelset's narrow band of 3 cells needs"), std::string::npos) << why;
}

TEST_F(MemoryLimit, WideBandIsClippedToWhatTheDomainReads) {
  // Bandwidth 1000 at cell 0.02 asked OpenVDB for a band 2000 cells across (~10^10
  // voxels); the domain reads none beyond its diagonal, so the values are the same as a
  // band just covering it, and memory stays small.
  Mesh tet;
  tet.vertices = {{0.1f, 0.1f, 0.1f}, {0.9f, 0.1f, 0.1f}, {0.1f, 0.9f, 0.1f}, {0.1f, 0.1f, 0.9f}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.02f, 0.02f, 0.02f});
  set_memory_limit_bytes(uint64_t(1) << 30);
  const GridRef wide = mesh_to_levelset(tet, d, 1000), exact = mesh_to_levelset(tet, d, 100);
  int64_t inside = 0;
  for (int64_t k = 0; k < wide->nz(); ++k)
    for (int64_t j = 0; j < wide->ny(); ++j)
      for (int64_t i = 0; i < wide->nx(); ++i) {
        ASSERT_EQ(wide->at(i, j, k), exact->at(i, j, k)) << i << " " << j << " " << k;
        inside += wide->at(i, j, k) > 0;
      }
  EXPECT_GT(inside, 0);
  EXPECT_LT(wide->at(49, 49, 49), -0.3f) << "the far corner is a true distance, not the band's clamp";
}

TEST_F(MemoryLimit, DoublingStringStopsWithTheLine) {
  const std::string err = run("string s = \"ab\";\nfor (int i = 0; i < 64; i++) {\n  s = s + s;\n}\n");
  EXPECT_NE(
      err.find("guard.felt:3:9: error: a string of 134217728 characters is longer than strings may be (64.00 MiB)"),
      std::string::npos)
      << err;
}

}  // namespace
}  // namespace felt
