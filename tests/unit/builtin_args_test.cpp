// Builtins read their arguments by name; optional arguments without a value are absent
// unless given (no sentinels); render() statistics go to the driver's error stream; -o
// names one image, so a second render() onto the same file is an error, not a silent
// overwrite.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "lang/driver.h"
#include "test_util.h"

namespace felt {
namespace {

namespace fs = std::filesystem;

const std::string kScene = R"(
camera cam = camera((0, 0, 3), (0, 0, 0), width = 8, height = 6);
domain box((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.1);
scalarfield d = sphere((0, 0, 0), 0.6);
)";

struct Outcome {
  int rc;
  std::string out, err;
};

Outcome run(const std::string& script, const std::string& output = "") {
  lang::ScriptOptions o;
  o.render.output = output;
  std::ostringstream out, err;
  const int rc = lang::run_script_text("args.felt", kScene + script, o, out, err);
  return {rc, out.str(), err.str()};
}

using BuiltinArgs = test::ScratchTest;

TEST_F(BuiltinArgs, EachRenderWritesItsOwnPathAndStatisticsGoToTheErrorStream) {
  const Outcome r = run("render(\"" + at("a.png") + "\", cam, d, box);\nrender(\"" + at("b.png") +
                        "\", cam, d, box, step = 0.05);\n");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(at("a.png")));
  EXPECT_TRUE(fs::exists(at("b.png")));
  EXPECT_EQ(r.out, "");  // nothing on the print stream
  EXPECT_NE(r.err.find("render: wrote " + at("a.png")), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("render: wrote " + at("b.png")), std::string::npos) << r.err;
}

TEST_F(BuiltinArgs, DashOWithTwoRendersOntoOneFileIsAnError) {
  const std::string two = "render(\"a.png\", cam, d, box);\nrender(\"b.png\", cam, d, box);\n";
  const Outcome r = run(two, at("o.png"));
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(
      r.err.find("args.felt:6:1: error: -o " + at("o.png") + " names one image, but this script renders more than one"),
      std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::exists(at("o.png")));  // the first image stays as written
  EXPECT_FALSE(fs::exists("a.png"));
  EXPECT_FALSE(fs::exists("b.png"));
}

TEST_F(BuiltinArgs, DashOWithAFramePatternKeepsEveryFrame) {
  const Outcome r =
      run("render(\"a.png\", cam, d, box, frame = 1);\nrender(\"b.png\", cam, d, box, frame = 2);\n", at("o.%04d.png"));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(at("o.0001.png")));
  EXPECT_TRUE(fs::exists(at("o.0002.png")));
}

// Options that used to be sentinels: 0 meant "the march step", -1 "no frame", 0 "no
// backscatter". Given explicitly, those values are now checked like any other.
TEST_F(BuiltinArgs, OptionalArgumentsWithoutDefaultsAreCheckedWhenGiven) {
  Outcome r = run("render(\"" + at("s.png") + "\", cam, d, box, shadowstep = 0);\n");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("error: render: shadow step must be positive"), std::string::npos) << r.err;
  r = run("render(\"" + at("f.png") + "\", cam, d, box, frame = -1);\n");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("error: render: frame must be 0 or more"), std::string::npos) << r.err;
  r = run("render(\"" + at("p.png") + "\", cam, d, box, phase = \"hg\", backscatter = 0.02);\n");
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("error: backscatter = ... is a parameter of phase = \"ff\", not \"hg\""), std::string::npos)
      << r.err;
  r = run("render(\"" + at("ok.png") + "\", cam, d, box, phase = \"ff\", backscatter = 0.02, shadowstep = 0.05);\n");
  EXPECT_EQ(r.rc, 0) << r.err;
}

TEST(BuiltinHelp, OmittedArgumentsSayWhatTheyMean) {
  std::ostringstream out;
  ASSERT_TRUE(lang::print_help("render", out));
  EXPECT_NE(out.str().find("float shadowstep = step"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("domain shadowdomain = bounds"), std::string::npos);
  EXPECT_NE(out.str().find("vectorfield emission = (0, 0, 0)"), std::string::npos);
}

}  // namespace
}  // namespace felt
