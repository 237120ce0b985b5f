// A small golden render of the default scene (examples/pyroclastic_sphere.felt):
// catches any change to what the renderer draws. Regenerate after an intended change:
//   build/felt --width 64 --height 48 --set shadowres=24 -o tests/render/default_scene_64x48.exr
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "lang/driver.h"
#include "read_exr.h"
#include "test_paths.h"

namespace felt {
namespace {

TEST(RenderGolden, DefaultSceneMatchesTheGoldenImage) {
  std::ifstream f(std::string(FELT_SOURCE_DIR) + "/examples/pyroclastic_sphere.felt");
  std::stringstream text;
  text << f.rdbuf();
  lang::ScriptOptions options;
  options.render.width = 64;
  options.render.height = 48;
  options.render.output = std::string(FELT_TEST_TMPDIR) + "/default_scene_64x48.exr";
  options.overrides["shadowres"] = "24";  // keeps the test fast, under sanitizers too
  std::ostringstream out, err;
  ASSERT_EQ(lang::run_script_text("pyroclastic_sphere.felt", text.str(), options, out, err), 0) << err.str();
  int w, h, gw, gh;
  const std::vector<float> got = test::read_exr(options.render.output, w, h);
  const std::vector<float> want =
      test::read_exr(std::string(FELT_SOURCE_DIR) + "/tests/render/default_scene_64x48.exr", gw, gh);
  ASSERT_EQ(w, gw);
  ASSERT_EQ(h, gh);
  double worst = 0, alpha_sum = 0;
  for (size_t i = 0; i < got.size(); ++i) worst = std::max(worst, double(std::fabs(got[i] - want[i])));
  for (size_t i = 3; i < got.size(); i += 4) alpha_sum += got[i];
  EXPECT_LT(worst, 2e-3);             // the same picture, up to libm differences
  EXPECT_GT(alpha_sum, 0.1 * w * h);  // and it is not empty
}

}  // namespace
}  // namespace felt
