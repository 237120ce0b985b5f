// geom/knife: knife cuts against an independent count of sign cells, volumes, knife
// order, pruning, and connected parts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "field/evaluate.h"
#include "geom/knife.h"
#include "geom/levelset_mesh.h"
#include "grid/cache.h"
#include "math/hash_rng.h"
#include "test_util.h"

namespace felt {
namespace {

const float kCell = test::full_size() ? 0.02f : 0.05f;

const Field& unit_sphere() {
  static const Field s = Field(1.0f) - length(identity());
  return s;
}

// Planes through the unit sphere: n . x - d with random unit n and |d| < 0.4.
std::vector<Field> random_planes(int n, uint32_t seed, std::vector<Vec3>* normals = nullptr,
                                 std::vector<float>* offsets = nullptr) {
  std::vector<Field> knives;
  for (int i = 0; i < n; ++i) {
    Vec3 v(unit_float(hash32(seed, uint32_t(i), 0)) - 0.5f, unit_float(hash32(seed, uint32_t(i), 1)) - 0.5f,
           unit_float(hash32(seed, uint32_t(i), 2)) - 0.5f);
    v = v / std::sqrt(dot(v, v));
    const float d = 0.8f * (unit_float(hash32(seed, uint32_t(i), 3)) - 0.5f);
    knives.push_back(dot(identity(), Field(v)) - Field(d));
    if (normals) normals->push_back(v);
    if (offsets) offsets->push_back(d);
  }
  return knives;
}

Domain region(float cell) { return Domain({-1.1f, -1.1f, -1.1f}, {2.2f, 2.2f, 2.2f}, {0, 0, 0}, {cell, cell, cell}); }

TEST(Knife, PieceCountIsTheNumberOfNonEmptySignCells) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    std::vector<Vec3> n;
    std::vector<float> d;
    const std::vector<Field> knives = random_planes(5, seed, &n, &d);
    const Domain r = region(0.05f);
    // Independently: the sign patterns of the knives at the cell centres inside.
    std::set<unsigned> patterns;
    for (int64_t k = 0; k < r.cells()[2]; ++k)
      for (int64_t j = 0; j < r.cells()[1]; ++j)
        for (int64_t i = 0; i < r.cells()[0]; ++i) {
          const Vec3 p = r.cell_center(i, j, k);
          if (!(1 - std::sqrt(dot(p, p)) > 0)) continue;
          unsigned s = 0;
          bool on_blade = false;
          for (size_t q = 0; q < n.size(); ++q) {
            const float v = dot(p, n[q]) - d[q];
            on_blade |= v == 0;
            s = s * 2 + (v > 0 ? 0 : 1);
          }
          if (!on_blade) patterns.insert(s);
        }
    CutStats stats;
    const std::vector<Field> pieces = knife_cut(unit_sphere(), knives, r, CutForm::Min, &stats);
    EXPECT_EQ(pieces.size(), patterns.size()) << seed;
    EXPECT_EQ(stats.patterns, 32);
    // Pruning tested fewer than the whole tree's 63 nodes, and every piece has an inside.
    EXPECT_LT(stats.tested, 63);
    for (const Field& f : pieces) EXPECT_TRUE(has_inside(f, r));
    // The notes' product form finds the same pieces.
    EXPECT_EQ(knife_cut(unit_sphere(), knives, r, CutForm::Product).size(), patterns.size());
  }
}

TEST(Knife, PieceVolumesSumToTheSphereAndKnifeOrderDoesNotMatter) {
  const Domain r = region(kCell);
  const std::vector<Field> knives = random_planes(5, 11);
  std::vector<Field> reversed(knives.rbegin(), knives.rend());
  const std::vector<Field> a = knife_cut(unit_sphere(), knives, r, CutForm::Min);
  const std::vector<Field> b = knife_cut(unit_sphere(), reversed, r, CutForm::Min);
  ASSERT_EQ(a.size(), b.size());
  std::vector<double> va, vb;
  for (const Field& f : a) va.push_back(integrate(mask(f), r));
  for (const Field& f : b) vb.push_back(integrate(mask(f), r));
  std::sort(va.begin(), va.end());
  std::sort(vb.begin(), vb.end());
  EXPECT_EQ(va, vb);
  double total = 0;
  for (const Field& f : a) total += levelset_to_mesh(f, r).volume();
  const double sphere = 4.0 / 3.0 * 3.14159265358979;
  EXPECT_NEAR(total / sphere, 1.0, kCell == 0.02f ? 0.01 : 0.03);
}

TEST(Knife, AWavyKnifesDisconnectedSideIsTwoParts) {
  const Domain r = region(0.04f);
  const Field x = component(identity(), 0);
  const Field knife = x * x - Field(0.25f);  // positive for |x| > 0.5: two caps of the sphere
  const std::vector<Field> cells = knife_cut(unit_sphere(), {knife}, r, CutForm::Min);
  ASSERT_EQ(cells.size(), 2u);
  const std::vector<Mesh> caps = mesh_components(levelset_to_mesh(cells[0], r));
  ASSERT_EQ(caps.size(), 2u);
  // Mirror images: the same volume, on either side of x = 0.
  EXPECT_NEAR(caps[0].volume(), caps[1].volume(), 0.02 * caps[0].volume());
  auto mean_x = [](const Mesh& m) {
    double s = 0;
    for (const Vec3& v : m.vertices) s += v.x;
    return s / double(m.vertices.size());
  };
  EXPECT_LT(mean_x(caps[0]) * mean_x(caps[1]), -0.25);  // one near x = 0.75, one near -0.75
  EXPECT_EQ(mesh_components(levelset_to_mesh(cells[1], r)).size(), 1u);
}

TEST(Knife, NothingOrNoKnivesGiveTheObviousPieces) {
  const Domain r = region(0.1f);
  EXPECT_EQ(knife_cut(unit_sphere(), {}, r, CutForm::Min).size(), 1u);
  // A knife missing the sphere leaves it whole, on one side.
  EXPECT_EQ(knife_cut(unit_sphere(), {component(identity(), 0) - Field(3.0f)}, r, CutForm::Min).size(), 1u);
  EXPECT_TRUE(knife_cut(Field(-1.0f), {component(identity(), 0)}, r, CutForm::Min).empty());
}

}  // namespace
}  // namespace felt
