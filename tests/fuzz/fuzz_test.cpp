// A seeded random-program fuzzer over the lexer, parser, checker and interpreter:
// random token soups, and mutations (token and byte level) of every golden script.
// Each program must finish with status 0, 1 or 2 — never crash, hang or trip a
// sanitizer. Runs are bounded: a small memory limit, a step limit, and a time budget
// (FELT_FUZZ_SECONDS, default 20) so CI stays fast; the seed is printed for replay.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lang/driver.h"
#include "math/hash_rng.h"
#include "test_paths.h"
#include "util/memory_limit.h"

namespace felt {
namespace {

class Rng {
 public:
  explicit Rng(uint32_t seed) : seed_(seed) {}
  uint32_t next() { return hash32(seed_, counter_++); }
  size_t below(size_t n) { return n ? next() % n : 0; }
  bool chance(int percent) { return below(100) < size_t(percent); }

 private:
  uint32_t seed_, counter_ = 0;
};

const std::vector<std::string>& vocabulary() {
  static const std::vector<std::string> v = {
      "int",         "float",       "bool",      "string",      "vector",      "matrix",   "scalarfield",
      "vectorfield", "matrixfield", "domain",    "scalarcache", "vectorcache", "func",     "return",
      "if",          "else",        "for",       "while",       "break",       "continue", "param",
      "include",     "true",        "false",     "x",           "y",           "f",        "a",
      "i",           "identity",    "grad",      "compose",     "advect",      "sqrt",     "print",
      "evaluate",    "cachewrite",  "cacheread", "perlin",      "fractalsum",  "cumulo",   "levelsetsurface",
      "size",        "mask",        "0",         "1",           "2.5",         "-3",       "1e30",
      "0.1",         "\"s\"",       "(",         ")",           "{",           "}",        "[",
      "]",           ",",           ";",         "+",           "-",           "*",        "/",
      "%",           "^",           "=",         "+=",          "-=",          "*=",       "/=",
      "++",          "--",          "==",        "!=",          "<",           "<=",       ">",
      ">=",          "&&",          "||",        "!",           "[]",          "\n",       "//",
      "/*",          "*/",          "@",         "\""};
  return v;
}

std::string token_soup(Rng& rng) {
  std::string s;
  const size_t n = 1 + rng.below(60);
  for (size_t i = 0; i < n; ++i) s += vocabulary()[rng.below(vocabulary().size())] + " ";
  return s;
}

std::string mutate(const std::string& text, Rng& rng) {
  std::string s = text;
  const size_t edits = 1 + rng.below(4);
  for (size_t e = 0; e < edits && !s.empty(); ++e) {
    const size_t at = rng.below(s.size());
    switch (rng.below(5)) {
      case 0: s.erase(at, 1 + rng.below(8)); break;                                         // delete
      case 1: s.insert(at, vocabulary()[rng.below(vocabulary().size())]); break;            // insert a token
      case 2: s[at] = char(rng.below(256)); break;                                          // any byte
      case 3: s.insert(at, s.substr(rng.below(s.size()), rng.below(40))); break;            // duplicate a piece
      case 4: s.insert(at, std::string(1 + rng.below(300), "({[-!"[rng.below(5)])); break;  // deep nesting
    }
  }
  return s;
}

std::vector<std::string> corpus() {
  std::vector<std::string> texts;
  for (const char* dir : {FELT_LANG_TEST_DIR, FELT_ERROR_TEST_DIR, FELT_NOTES_DIR})
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".felt") continue;
      std::ifstream f(entry.path());
      std::stringstream s;
      s << f.rdbuf();
      texts.push_back(s.str());
    }
  return texts;
}

TEST(Fuzz, RandomAndMutatedProgramsNeverCrash) {
  const char* env_seconds = std::getenv("FELT_FUZZ_SECONDS");
  const double budget = env_seconds ? std::atof(env_seconds) : 20.0;
  const char* env_seed = std::getenv("FELT_FUZZ_SEED");
  const uint32_t seed = env_seed ? uint32_t(std::strtoul(env_seed, nullptr, 10)) : 20261214u;
  std::printf("fuzz seed %u (set FELT_FUZZ_SEED to replay), budget %.0f s\n", seed, budget);
  set_memory_limit_bytes(16u << 20);
  const std::vector<std::string> base = corpus();
  ASSERT_GT(base.size(), 50u);
  Rng rng(seed);
  lang::ScriptOptions options;
  options.max_steps = 20000;
  const auto start = std::chrono::steady_clock::now();
  int runs = 0, by_status[3] = {0, 0, 0};
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < budget) {
    const std::string program = rng.chance(30) ? token_soup(rng) : mutate(base[rng.below(base.size())], rng);
    std::ostringstream out, err;
    const int rc = lang::run_script_text("fuzz.felt", program, options, out, err);
    ASSERT_TRUE(rc >= 0 && rc <= 2) << "status " << rc << " for program:\n" << program;
    ++by_status[rc];
    ++runs;
  }
  set_memory_limit_bytes(0);
  std::printf("fuzz: %d programs (%d ran, %d script errors, %d usage errors)\n", runs, by_status[0], by_status[1],
              by_status[2]);
  EXPECT_GT(runs, 100);
  EXPECT_GT(by_status[0], 0);  // some mutations still run
  EXPECT_GT(by_status[1], 0);  // and most are rejected cleanly
}

}  // namespace
}  // namespace felt
