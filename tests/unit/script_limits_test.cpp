// Scripts at the edges: long generated chains, runaway loops, the sandbox's budgets.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>

#include "field/node.h"
#include "lang/driver.h"
#include "test_util.h"
#include "util/memory_limit.h"
#include "util/sandbox.h"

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
  const Outcome r =
      run("float x = " + chain("1.0", "+", "1.0", 50000) + " + \"s\" + " + chain("1.0", "+", "1.0", 10) + ";\n");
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

// f(x) = f(x + f(x)) doubles the lowered program each time round: exponential work
// from a linear graph. The compiler's budget stops it with the line of the evaluate.
TEST(ScriptLimits, SelfComposedFieldStopsAtTheCompileBudget) {
  set_memory_limit_bytes(uint64_t(64) << 20);
  const Outcome r =
      run("vectorfield f = identity();\nfor (int i = 0; i < 30; i++) {\n"
          "  f = compose(f, identity() + (f[0], f[1], f[2]));\n}\nprint(evaluate(f, (0.1, 0.2, 0.3)));\n");
  set_memory_limit_bytes(0);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(
      r.err.find("limits.felt:5:7: error: the field is too large to compile: it lowers to more than 131072 operations"),
      std::string::npos)
      << r.err;
}

TEST(ScriptLimits, GraphNodeBudgetStopsAtTheStatement) {
  Node::set_max_live_nodes(Node::live_count() + 500);
  const Outcome r =
      run("scalarfield f = identity()[0];\nfor (int i = 0; i < 100000; i++) {\n  f = f * f + float(i);\n}\n");
  Node::set_max_live_nodes(0);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("limits.felt:3:3: error: field expressions hold"), std::string::npos) << r.err;
}

// Arrays of plain numbers hold them as numbers, and assignment shares an array until one
// holder writes to it: 10^7 floats fit a 64 MiB limit (they took 1.2 GB as Values), and
// twenty names for them cost nothing more.
TEST(Arrays, PlainElementsAreCompactAndSharedUntilWritten) {
  const MemoryLimitScope limit(uint64_t(64) << 20, true);
  const Outcome r =
      run("float[] a;\na[9999999] = 1.0;\nfloat[] copies;\n"
          "for (int i = 0; i < 20; i++) {\n  float[] b = a;\n  b[i] = 2.0;\n  copies[i] = b[i] + a[i];\n}\n"
          "print(copies[19], a[19], a[9999999]);\nint[] n;\nn[2] = 5;\nint[] m = n;\nm[0] += 3;\nprint(n, m);\n"
          "vector[] v;\nv[1] = (1, 2, 3);\nvector[] w = v;\nw[0] = (4, 5, 6);\nprint(v, w);\n"
          "func float[] bump(float[] x) { x[0] = x[0] + 1; return x; }\nfloat[] once = bump(a);\n"
          "print(a[0], once[0]);\n");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "2 0 1\n[0, 0, 5] [3, 0, 5]\n[(0, 0, 0), (1, 2, 3)] [(4, 5, 6), (1, 2, 3)]\n0 1\n");
  // Values of other kinds are 120 bytes each, and a copy on write counts like growth.
  const Outcome fields = run("scalarfield[] s;\ns[9999999] = 1.0;\n");
  EXPECT_EQ(fields.status, 1);
  EXPECT_NE(fields.err.find("limits.felt:2:2: error: an array of 10000000 elements needs 1.12 GiB"), std::string::npos)
      << fields.err;
  const Outcome copy = run("float[] a;\na[9999999] = 1.0;\nfloat[] b = a;\nfloat[] c = a;\na[0] = 2.0;\n"
                           "b[0] = 3.0;\nc[0] = 4.0;\nfloat[] d = a;\nd[0] = 5.0;\n");
  EXPECT_EQ(copy.status, 0) << copy.err;  // 40 MB each, but one copy at a time shares
}

class Sandbox : public test::ScratchTest {};

TEST_F(Sandbox, RunawayLoopStopsAtTheDefaultStepBudget) {
  ScriptOptions options;
  options.sandbox = dir_.string();
  const uint64_t limit_before = memory_limit_bytes();
  const Outcome r = run("while (true) {\n}\n", options);
  // The sandbox and its memory limit end with the run.
  EXPECT_EQ(current_sandbox().root, "");
  EXPECT_EQ(memory_limit_bytes(), limit_before);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("stopped after " + std::to_string(kSandboxSteps) + " statements (the step limit)"),
            std::string::npos)
      << r.err;
}

TEST_F(Sandbox, WritesStayInside) {
  ScriptOptions options;
  options.sandbox = dir_.string();
  const std::string ball =
      "domain d((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.2);\nshape s = ls2shape(sphere((0, 0, 0), 0.5), d);\n";
  const Outcome in = run(ball + "writeshape(s, \"" + at("in.obj") + "\");\n", options);
  const Outcome out = run(ball + "writeshape(s, \"" + at("../out.obj") + "\");\n", options);
  EXPECT_EQ(in.status, 0) << in.err;
  EXPECT_TRUE(std::filesystem::exists(at("in.obj")));
  EXPECT_EQ(out.status, 1);
  EXPECT_NE(out.err.find("limits.felt:3:1: error: cannot write"), std::string::npos) << out.err;
  EXPECT_NE(out.err.find("it is outside the sandbox"), std::string::npos) << out.err;
  EXPECT_FALSE(std::filesystem::exists(at("../out.obj")));
}

// A link in the sandbox whose target does not exist yet and lies outside: every writer
// would have followed it out. Each is refused, and nothing appears outside.
TEST_F(Sandbox, DanglingLinksOutOfTheSandboxAreNotFollowed) {
  std::filesystem::create_directories(at("box"));
  std::filesystem::create_directories(at("outside"));
  ScriptOptions options;
  options.sandbox = at("box");
  const std::string ball =
      "domain d((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.25);\nshape s = ls2shape(sphere((0, 0, 0), 0.5), d);\n";
  const std::vector<std::pair<std::string, std::string>> writes = {
      {"shape.ply", "writeshape(s, \"@\");\n"},
      {"cache.vdb", "scalarcache c(d);\nwritecache(c, \"@\", \"c\");\n"},
      {"image.png", "camera cam((0, 0, 4), (0, 0, 0), (0, 1, 0), 40, 8, 6);\nrender(\"@\", cam, scalarfield(1), d);\n"},
      {"image.exr",
       "camera cam((0, 0, 4), (0, 0, 0), (0, 1, 0), 40, 8, 6);\nrender(\"@\", cam, scalarfield(1), d);\n"}};
  for (const auto& [name, call] : writes) {
    std::filesystem::create_symlink(at("outside/" + name), at("box/" + name));
    std::string script = ball + call;
    script.replace(script.find('@'), 1, at("box/" + name));
    const Outcome r = run(script, options);
    EXPECT_EQ(r.status, 1) << name << ": " << r.err;
    EXPECT_NE(r.err.find("it is outside the sandbox"), std::string::npos) << name << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(at("outside/" + name))) << name;
  }
  // A dangling link that stays inside is written through: the file appears at its
  // target, and the link stays a link.
  std::filesystem::create_symlink(at("box/real.ply"), at("box/inside.ply"));
  const Outcome r = run(ball + "writeshape(s, \"" + at("box/inside.ply") + "\");\n", options);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(at("box/real.ply")));
  EXPECT_TRUE(std::filesystem::is_symlink(at("box/inside.ply")));
}

TEST_F(Sandbox, ReadsStayInsideUnlessAllowed) {
  std::filesystem::create_directories(at("box"));
  std::filesystem::create_directories(at("lib"));
  std::ofstream(at("lib/secret.felt")) << "the secret line\n";
  std::ofstream(at("lib/ok.felt")) << "float shared = 2;\n";
  ScriptOptions options;
  options.sandbox = at("box");
  // Outside: refused without a word of the file's text (a parse error would quote it).
  const Outcome secret = run("include \"" + at("lib/secret.felt") + "\";\n", options);
  EXPECT_EQ(secret.status, 1);
  EXPECT_NE(secret.err.find("it is outside the sandbox"), std::string::npos) << secret.err;
  EXPECT_EQ(secret.err.find("the secret line"), std::string::npos) << secret.err;
  const Outcome passwd = run("include \"/etc/passwd\";\n", options);
  EXPECT_EQ(passwd.status, 1);
  EXPECT_EQ(passwd.err.find("root:"), std::string::npos) << passwd.err;
  const Outcome cache = run("scalarcache f = readcache(\"" + at("lib/none.vdb") + "\", \"c\");\n", options);
  EXPECT_EQ(cache.status, 1);
  EXPECT_NE(cache.err.find("it is outside the sandbox"), std::string::npos) << cache.err;
  // The standard library is built in, and a folder can be let in.
  options.readable = {at("lib")};
  const Outcome allowed =
      run("include \"" + at("lib/ok.felt") + "\";\ninclude \"cumulo.felt\";\nprint(shared);\n", options);
  EXPECT_EQ(allowed.status, 0) << allowed.err;
  EXPECT_EQ(allowed.out, "2\n");
  // An empty sandbox is a mistake, not "no sandbox".
  ScriptOptions empty;
  empty.readable = {at("lib")};
  EXPECT_EQ(run("print(1);\n", empty).status, 2);
}

// The time budget stops work inside one builtin call, which the step budget cannot:
// the cache below takes minutes; the run stops at the budget, at the call's line.
TEST_F(Sandbox, TimeLimitStopsALongBuiltin) {
  ScriptOptions options;
  options.sandbox = dir_.string();
  options.time_limit = 0.5;
  const auto start = std::chrono::steady_clock::now();
  const Outcome r = run("domain d((-1, -1, -1), (2, 2, 2), (0, 0, 0), 0.004);\n"
                        "scalarcache c(d);\ncachewrite(c, fractalsum(perlin(), 12, 1, 2, 0.5));\n",
                        options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("limits.felt:3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("stopped after 0.5 s (the time limit)"), std::string::npos) << r.err;
  EXPECT_LT(seconds, 30);
}

}  // namespace
}  // namespace felt::lang
