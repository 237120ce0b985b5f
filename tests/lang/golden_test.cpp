// The golden driver: runs every tests/lang and tests/errors script through the felt
// binary and compares with the expectations written in the script itself:
//   // expect: TEXT                one line of stdout, in order
//   // expect error L:C: MESSAGE   a diagnostic at line L, column C (exact message; a
//                                 trailing "..." makes it a prefix; no L:C: matches
//                                 a diagnostic anywhere, e.g. in an included file)
//   // expect warning L:C: MESSAGE
//   // expect exit N               the exit status (default 0, or 1 if errors are expected)
//   // args: ARGS                  extra command-line arguments after the script
// A script must produce exactly the errors it expects: no more (no cascades), no fewer.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include "test_paths.h"

namespace {

namespace fs = std::filesystem;

struct Expectations {
  std::vector<std::string> out;
  std::vector<std::string> errors;    // "L:C: message"
  std::vector<std::string> warnings;  // "L:C: message"
  int exit_code = -1;
  std::string args;
};

Expectations read_expectations(const fs::path& p) {
  Expectations e;
  std::ifstream f(p);
  std::string line;
  // The text after "// <key>" on a line, if the line has it.
  auto after = [&](const std::string& key, std::string& rest) {
    const size_t at = line.find("// " + key);
    if (at == std::string::npos) return false;
    rest = line.substr(at + 3 + key.size());
    return true;
  };
  std::string rest;
  while (std::getline(f, line)) {
    if (after("expect: ", rest) || after("expect:", rest)) e.out.push_back(rest);
    else if (after("expect error ", rest)) e.errors.push_back(rest);
    else if (after("expect warning ", rest)) e.warnings.push_back(rest);
    else if (after("expect exit ", rest)) e.exit_code = std::stoi(rest);
    else if (after("args: ", rest)) e.args = rest;
  }
  if (e.exit_code < 0) e.exit_code = e.errors.empty() ? 0 : 1;
  return e;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::stringstream s(text);
  std::string l;
  while (std::getline(s, l)) v.push_back(l);
  return v;
}

std::vector<std::string> scripts() {
  std::vector<std::string> v;
  for (const char* dir : {FELT_LANG_TEST_DIR, FELT_ERROR_TEST_DIR})
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".felt") v.push_back(entry.path().string());
  std::sort(v.begin(), v.end());
  return v;
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, Script) {
  const fs::path script = GetParam();
  const Expectations want = read_expectations(script);
  const std::string out = std::string(FELT_TEST_TMPDIR) + "/" + script.stem().string() + ".out";
  const std::string err = std::string(FELT_TEST_TMPDIR) + "/" + script.stem().string() + ".err";
  // Run in the scratch directory, so files a script writes stay out of the source tree.
  const std::string cmd = "cd '" + std::string(FELT_TEST_TMPDIR) + "' && '" + FELT_BINARY + "' run '" +
                          script.string() + "' " + want.args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "felt crashed on " << script;
  const int code = WEXITSTATUS(status);
  const std::string stdout_text = slurp(out), stderr_text = slurp(err);
  EXPECT_EQ(code, want.exit_code) << "stderr:\n" << stderr_text;
  EXPECT_EQ(lines_of(stdout_text), want.out) << "stderr:\n" << stderr_text;
  const std::string name = script.filename().string();
  int errors = 0, warnings = 0;
  for (const std::string& l : lines_of(stderr_text)) {
    errors += l.find(": error: ") != std::string::npos;
    warnings += l.find(": warning: ") != std::string::npos;
  }
  for (const std::string& e : want.errors) {
    const std::string needle = e.find(": ") != std::string::npos && std::isdigit(static_cast<unsigned char>(e[0]))
                                   ? name + ":" + e.substr(0, e.find(": ")) + ": error: " + e.substr(e.find(": ") + 2)
                                   : "error: " + e;
    const bool prefix = needle.size() >= 3 && needle.compare(needle.size() - 3, 3, "...") == 0;
    const std::string find = prefix ? needle.substr(0, needle.size() - 3) : needle + "\n";
    EXPECT_NE(stderr_text.find(find), std::string::npos) << "missing: " << needle << "\nstderr:\n" << stderr_text;
  }
  for (const std::string& w : want.warnings) {
    const std::string needle = name + ":" + w.substr(0, w.find(": ")) + ": warning: " + w.substr(w.find(": ") + 2);
    EXPECT_NE(stderr_text.find(needle + "\n"), std::string::npos) << "missing: " << needle << "\nstderr:\n"
                                                                  << stderr_text;
  }
  EXPECT_EQ(errors, int(want.errors.size())) << "stderr:\n" << stderr_text;
  EXPECT_EQ(warnings, int(want.warnings.size())) << "stderr:\n" << stderr_text;
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = fs::path(info.param).parent_path().filename().string() + "_" + fs::path(info.param).stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(Lang, Golden, ::testing::ValuesIn(scripts()), test_name);

}  // namespace
