// Scripts at the edges: long generated chains, runaway loops, the sandbox's budgets.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "lang/driver.h"

namespace felt::lang {
namespace {

struct Outcome {
  int status;
  std::string out, err;
};

Outcome run(const std::string& text, const ScriptOptions& options = {}) {
  std::ostringstream out, err;
  const int status = run_script_text("limits.felt", text, options, out, err);
  return {status, out.str(), err.str()};
}

// `first op term op term ...` with n terms after the first.
std::string chain(const std::string& first, const std::string& op, const std::string& term, int n) {
  std::string s = first;
  for (int i = 0; i < n; ++i) s += op + term;
  return s;
}

// A chain 10 times longer than the checker's old recursion limit: parsed, checked, run
// and destroyed with no recursion proportional to its length.
constexpr int kLong = 200000;

TEST(ScriptLimits, LongArithmeticChainSums) {
  const Outcome r = run("int n = " + chain("0", "+", "1", kLong) + ";\nprint(n);\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, std::to_string(kLong) + "\n");
}

TEST(ScriptLimits, LongMixedChainKeepsPrecedence) {
  // Each `+ 2*3 - 4/2` adds 4: products bind tighter however long the chain.
  const Outcome r = run("int n = " + chain("0", "+", "2*3 - 4/2", kLong / 4) + ";\nprint(n);\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, std::to_string(kLong) + "\n");
}

TEST(ScriptLimits, LongLogicChainShortCircuits) {
  // The division by zero at the end is never evaluated: the first false decides.
  const Outcome r = run("int z = 0;\nbool b = " + chain("false", " && ", "true", kLong) +
                    " && 1/z == 1;\nprint(b);\nprint(" + chain("false", " || ", "false", kLong) + " || true);\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "false\ntrue\n");
}

TEST(ScriptLimits, LongStringChainConcatenates) {
  const Outcome r = run("string s = " + chain("\"\"", "+", "\"ab\"", kLong / 4) + ";\nprint(s);\n");
  ASSERT_EQ(r.status, 0) << r.err;
  std::string expected;
  for (int i = 0; i < kLong / 4; ++i) expected += "ab";
  EXPECT_EQ(r.out, expected + "\n");
}

TEST(ScriptLimits, LongFieldChainEvaluates) {
  const Outcome r = run("scalarfield f = " + chain("identity()[0]", "+", "identity()[1]", 20000) +
                    ";\nprint(evaluate(f, (1.0, 0.5, 0.0)));\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "10001\n");
}

TEST(ScriptLimits, TypeErrorDeepInAChainPointsAtIt) {
  const Outcome r = run("float x = " + chain("1.0", "+", "1.0", 50000) + " + \"s\" + " + chain("1.0", "+", "1.0", 10) + ";\n");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("limits.felt:1:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot add"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 1000u) << "the excerpt of a long line is a window, not the line";
}

TEST(ScriptLimits, ChainedAssignmentsHaveALimit) {
  EXPECT_EQ(run("float a = 0.0;\nfloat b = 0.0;\na = b = 2.0;\nprint(a + b);\n").out, "4\n");
  const Outcome r = run("float a = 0.0;\n" + chain("a", " = ", "a", 100000) + " = 1.0;\n");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("too many chained assignments"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace felt::lang
