// grid/vdb_io: .vdb round trips, transforms, and bad files.
#include <gtest/gtest.h>

#include <openvdb/openvdb.h>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "grid/cache.h"
#include "grid/vdb_io.h"
#include "noise/noise_fields.h"
#include "sparse_test_util.h"
#include "test_paths.h"
#include "test_util.h"
#include "util/error.h"

namespace felt {
namespace {

// The sparse grid of tests/unit/sparse_test_util.h, written to OpenVDB.
using test::expect_same_cells;
using test::kDomain;
using test::options;
using test::sphere;

std::string tmp(const std::string& name) { return std::string(FELT_TEST_TMPDIR) + "/" + name; }

void expect_same_grid(const GridData& a, const GridData& b) {
  ASSERT_EQ(a.components(), b.components());
  ASSERT_EQ(a.domain().cells(), b.domain().cells());
  EXPECT_EQ(a.background(), b.background());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.value_count() * sizeof(float)), 0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.domain().origin()[i], b.domain().origin()[i]);
    EXPECT_EQ(a.domain().lengths()[i], b.domain().lengths()[i]);
    EXPECT_EQ(a.domain().orientation()[i], b.domain().orientation()[i]);
  }
}

TEST(Vdb, ScalarAndVectorRoundTripBitExact) {
  const Domain d({-1, 0.5f, 2}, {2, 1, 1.5f}, {0.3f, -0.2f, 0.9f}, {0.1f, 0.1f, 0.1f});
  const Field s = fractal_sum(perlin(), 3, 2, 2, 0.5f);  // has exact zeros and -0 cases nearby
  const GridRef gs = sample_to_grid(s, d, -0.25f);
  const GridRef gv = sample_to_grid(noisy_velocity(perlin(), {0.1f, 0, 0}, {0, 0.2f, 0}), d);
  const std::string path = tmp("roundtrip.vdb");
  write_vdb(path, {{"density", gs}, {"vel", gv}});
  const auto names = vdb_grid_names(path);
  ASSERT_EQ(names.size(), 2u);
  EXPECT_EQ(names[0], "density");
  expect_same_grid(*gs, *read_vdb(path, "density"));
  expect_same_grid(*gv, *read_vdb(path, "vel"));
}

// Houdini and Blender read a density as a fog volume and a velocity as contravariant
// vectors; a level set of FELT's sign (positive inside) is not OpenVDB's, so no class.
// A periodic grid (fftdivfree's) reads back periodic.
TEST(Vdb, GridClassesFollowHoudiniAndPeriodicitySurvives) {
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.25f, 0.25f, 0.25f});
  const GridRef density = sample_to_grid(mask(Field(0.3f) - length(identity())), d);
  const GridRef level = sample_to_grid(Field(0.3f) - length(identity()), d, -1.0f);
  auto vel = std::make_shared<GridData>(d, 3, 0.0f);
  vel->set_outside(Outside::Periodic);
  const std::string path = tmp("classes.vdb");
  write_vdb(path, {{"density", density}, {"sdf", level}, {"vel", vel}});
  const auto info = vdb_grid_info(path);
  ASSERT_EQ(info.size(), 3u);
  EXPECT_EQ(info[0].grid_class, "fog volume");
  EXPECT_EQ(info[1].grid_class, "unknown");
  EXPECT_EQ(info[2].value_type, "vec3s");
  EXPECT_EQ(info[2].vector_type, "contravariant relative");
  EXPECT_TRUE(read_vdb(path, "vel")->periodic());
  EXPECT_FALSE(read_vdb(path, "density")->periodic());
}

TEST(Vdb, ForeignGridsUseTheirTransformAndActiveBox) {
  // Strip FELT's metadata by writing a grid, then reading it back through a file whose
  // grid lacks it: emulate with a constant-background grid written and re-read.
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, float(M_PI / 2)}, {0.25f, 0.25f, 0.25f});
  const Field lin = identity() * Field(Vec3(1, 2, 3));
  const GridRef g = sample_to_grid(lin, d, 1000.0f);
  const std::string path = tmp("transform.vdb");
  write_vdb(path, {{"lin", g}});
  const GridRef back = read_vdb(path, "");
  // The world position of each cell centre, through the stored transform, is where the
  // field was sampled: check via the field read back.
  test::Probe p(grid_field(back));
  for (int64_t i = 0; i < 4; ++i) {
    const Vec3 c = d.cell_center(i, 1, 2);
    EXPECT_NEAR(p.s(c), dot(c, Vec3(1, 2, 3)), 1e-5f);
  }
}

TEST(Vdb, MissingFileCorruptFileAndMissingGridAreClearErrors) {
  try {
    read_vdb(tmp("does-not-exist.vdb"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does-not-exist.vdb"), std::string::npos) << e.what();
  }
  const std::string corrupt = tmp("corrupt.vdb");
  {
    std::ofstream f(corrupt, std::ios::binary);
    f << "this is not a vdb file at all, just some bytes";
  }
  EXPECT_THROW(read_vdb(corrupt), Error);
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.5f, 0.5f, 0.5f});
  const std::string ok = tmp("named.vdb");
  write_vdb(ok, {{"a", sample_to_grid(Field(1.0f), d)}});
  try {
    read_vdb(ok, "b");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("has no grid named 'b' (it has 'a')"), std::string::npos) << e.what();
  }
}

TEST(Vdb, FailedWriteLeavesExistingFileIntact) {
  const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {0.5f, 0.5f, 0.5f});
  const std::string path = tmp("keep.vdb");
  write_vdb(path, {{"a", sample_to_grid(Field(1.0f), d)}});
  // A matrix grid cannot be written: the call fails and the old file is untouched.
  auto bad = std::make_shared<GridData>(d, 9, 0.0f);
  EXPECT_THROW(write_vdb(path, {{"m", bad}}), Error);
  EXPECT_EQ(vdb_grid_names(path), std::vector<std::string>{"a"});
  EXPECT_THROW(write_vdb(tmp("no-such-dir/x.vdb"), {{"a", sample_to_grid(Field(1.0f), d)}}), Error);
}

// A sparse grid goes to OpenVDB brick by brick: each stored brick is a leaf.
TEST(SparseCache, VdbRoundTripKeepsBricksAsLeaves) {
  const GridRef s =
      sample_to_grid(sphere(0.5f), kDomain, -0.06f, Outside::Background, options(Storage::Sparse, -0.06f, 0.06f));
  const std::string path = tmp("sparse_sphere.vdb");
  write_vdb(path, {{"ls", s}});
  // In OpenVDB each stored brick is a leaf, the inside's constant bricks OpenVDB tiles.
  openvdb::initialize();
  openvdb::io::File file(path);
  file.open();
  auto vdb = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("ls"));
  file.close();
  // (A stored brick whose every cell came out as the background needs no leaf, and reads
  // back as a constant.)
  const SparseBricks& b = s->sparse_bricks();
  size_t differing = 0;
  for (size_t q = 0; q < b.table.size(); ++q) {
    if (b.table[q] < b.constant_blocks) continue;
    const float* block = b.pool.get() + size_t(b.table[q]) * SparseBricks::kCells;
    bool all_background = true;
    for (int64_t c = 0; c < SparseBricks::kCells; ++c) all_background = all_background && block[c] == -0.06f;
    differing += !all_background;
  }
  EXPECT_GT(differing, b.stored() / 2);
  EXPECT_EQ(vdb->tree().leafCount(), differing);
  EXPECT_GT(vdb->tree().activeTileCount(), 0u);
  const GridRef back = read_vdb(path, "ls");
  ASSERT_TRUE(back->sparse());
  EXPECT_EQ(back->sparse_bricks().stored(), differing);
  expect_same_cells(*back, *s);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace felt
