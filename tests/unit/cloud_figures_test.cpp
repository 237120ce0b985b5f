// The chapter 3 figure scripts (examples/bunny_cloud.felt, bunny_spatial.felt) run at
// small size, and what they write has the properties the figures illustrate: layers only
// add volume (fig. 3.3), billow only clears (figs. 3.4/3.5), advection moves material
// (fig. 3.7), and spatial control leaves the undisplaced region on the base surface
// (fig. 3.8).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "field/evaluate.h"
#include "geom/levelset_mesh.h"
#include "geom/mesh_io.h"
#include "grid/cache.h"
#include "lang/driver.h"
#include "read_exr.h"
#include "test_paths.h"

namespace felt {
namespace {

const std::string kSource = FELT_SOURCE_DIR, kTmp = FELT_TEST_TMPDIR;

// Runs an example at test size (coarse level sets, tiny images) with extra params.
void run_example(const std::string& name, std::map<std::string, std::string> params) {
  lang::ScriptOptions options;
  options.overrides = {
      {"mesh", kSource + "/data/bunny.obj"}, {"cell", "0.4"}, {"width", "24"}, {"height", "18"}, {"shadowres", "16"}};
  for (const auto& [k, v] : params) options.overrides[k] = v;
  std::ostringstream out, err;
  const int rc = lang::run_script(kSource + "/examples/" + name, options, out, err);
  ASSERT_EQ(rc, 0) << err.str();
}

// Volume of the displaced bunny written by bunny_cloud.felt with these settings.
double cloud_volume(const std::string& tag, std::map<std::string, std::string> params) {
  const std::string mesh = kTmp + "/fig_" + tag + ".obj";
  params["meshout"] = mesh;
  params["output"] = kTmp + "/fig_" + tag + ".exr";
  run_example("bunny_cloud.felt", params);
  return read_mesh(mesh).volume();
}

// Each layer adds |N| >= 0 to the level set. The runs cache their early layers on
// different grids (coarse to fine by layer count), so the volumes are not nested exactly;
// they grow by 7-70% per layer at this size, far beyond the 2% asked.
TEST(CloudFigures, LayersOnlyAddVolume) {  // fig. 3.3
  const double bunny = read_mesh(kSource + "/data/bunny.obj").volume();
  double previous = 0;
  for (int layers = 0; layers <= 3; ++layers) {
    const double v =
        cloud_volume("layers" + std::to_string(layers), {{"layers", std::to_string(layers)}, {"billow", "0"}});
    if (layers == 0) EXPECT_NEAR(v / bunny, 1.0, 0.1);  // the bare level set, at 0.4 cells
    else EXPECT_GT(v, previous * 1.02) << layers;
    previous = v;
  }
}

TEST(CloudFigures, BillowOnlyClears) {  // figs. 3.4 and 3.5
  // With two layers the second is cleared by a factor clamp(|N1|/Q)^billow <= 1 that
  // falls as billow grows, sampled where the first layer put the surface: volumes fall.
  const double one = cloud_volume("billow_one", {{"layers", "1"}});
  double previous = cloud_volume("billow_0", {{"layers", "2"}, {"billow", "0"}});
  for (const char* b : {"0.33", "0.5", "0.67", "1", "2"}) {
    const double v = cloud_volume(std::string("billow2_") + b, {{"layers", "2"}, {"billow", b}});
    EXPECT_LT(v, previous) << b;
    EXPECT_GT(v, one) << b;
    previous = v;
  }
  // Three layers, as the figure: large billow clears most of the last two.
  const double soft = cloud_volume("billow3_0.33", {{"layers", "3"}, {"billow", "0.33"}});
  const double hard = cloud_volume("billow3_2", {{"layers", "3"}, {"billow", "2"}});
  EXPECT_LT(hard, soft);
  EXPECT_GT(hard, one);
}

TEST(CloudFigures, AdvectionMovesTheCloud) {  // fig. 3.7
  int w, h;
  std::vector<float> alpha[2];
  const char* amounts[2] = {"0", "2.5"};
  for (int i = 0; i < 2; ++i) {
    const std::string out = kTmp + "/fig_advect" + amounts[i] + ".exr";
    run_example("bunny_cloud.felt", {{"advection", amounts[i]}, {"output", out}});
    const std::vector<float> px = test::read_exr(out, w, h);
    for (size_t p = 3; p < px.size(); p += 4) alpha[i].push_back(px[p]);
  }
  double covered = 0, moved = 0;
  for (size_t p = 0; p < alpha[0].size(); ++p) {
    covered += alpha[0][p] > 0.5f;
    moved += std::fabs(alpha[0][p] - alpha[1][p]) > 0.2f;
  }
  EXPECT_GT(covered, 0.05 * double(alpha[0].size()));  // the cloud is in the picture
  EXPECT_GT(moved, 0.1 * covered);                     // and strong advection reshapes it
}

TEST(CloudFigures, SpatialControlLeavesTheTailOnTheBaseSurface) {  // fig. 3.8
  const std::string mesh = kTmp + "/fig_spatial.obj";
  run_example("bunny_spatial.felt", {{"cell", "0.25"}, {"meshout", mesh}, {"output", kTmp + "/fig_spatial.exr"}});
  const Mesh cloud = read_mesh(mesh);
  const Domain region({-11, -5, -8}, {20, 20, 16}, {0, 0, 0}, {0.25f, 0.25f, 0.25f});
  const Field base = grid_field(mesh_to_levelset(read_mesh(kSource + "/data/bunny.obj"), region, 30));
  const std::vector<float> ls = evaluate_points(compile({base}), cloud.vertices);
  // Distance of the cloud's surface from the bunny's: none where the ramp is 0 (behind
  // x = 3, plus the splat radius), a pyroclastic layer where it is 1 (ahead of x = -3).
  double tail = 0, head = 0;
  int nt = 0, nh = 0;
  for (size_t i = 0; i < ls.size(); ++i) {
    if (cloud.vertices[i].x > 4.6f) tail += std::fabs(ls[i]), ++nt;
    if (cloud.vertices[i].x < -3.5f) head += std::fabs(ls[i]), ++nh;
  }
  ASSERT_GT(nt, 20);
  ASSERT_GT(nh, 20);
  tail /= nt;
  head /= nh;
  EXPECT_LT(tail, 0.1);
  EXPECT_GT(head, 4 * tail + 0.2);
}

}  // namespace
}  // namespace felt
