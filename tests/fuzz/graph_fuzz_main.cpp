// felt_graph_fuzz [count] [seed]: the random-graph differential fuzzer. Prints the
// tally, and each failure minimised to a FELT script; exits 1 if any check failed.
// Without a count, 10^5 expressions, or 2 x 10^3 at FELT_TEST_SIZE=small (the sanitizer
// runs, 9x slower), the gradient check on the first 10^4 of them (it is the slowest, and
// meets ill-conditioned expressions beyond that: docs/reliability.md); with a count,
// every check on every expression. docs/reliability.md records a 10^6 run.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "random_graph.h"
#include "util/parallel.h"

// felt_graph_fuzz --compiled [count] [seed]: the compiled backend against the interpreter,
// `count` expressions (default 2000) in kernels of 250 each.
int compiled_fuzz(int argc, char** argv) {
  const uint64_t count = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 2000;
  const uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1;
  const auto start = std::chrono::steady_clock::now();
  constexpr uint64_t kGroup = 250;
  uint64_t expressions = 0, failures = 0;
  std::string report;
  for (uint64_t g = 0; g * kGroup < count; ++g) {
    const felt::fuzz::Tally t = felt::fuzz::run_compiled(seed * 7919 + g, std::min(kGroup, count - g * kGroup), report);
    expressions += t.expressions;
    failures += t.failures;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s", report.c_str());
  std::printf("felt_graph_fuzz --compiled: %llu expressions (seed %llu), %llu differ from the interpreter, %.1f s\n",
              (unsigned long long)expressions, (unsigned long long)seed, (unsigned long long)failures, seconds);
  return failures ? 1 : 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--compiled") return compiled_fuzz(argc, argv);
  const char* size = std::getenv("FELT_TEST_SIZE");
  const bool small = size != nullptr && std::string(size) == "small";
  const uint64_t count = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : (small ? 2000 : 100000);
  const uint64_t gradient_count = argc > 1 ? count : 10000;
  const uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const auto start = std::chrono::steady_clock::now();
  // Expressions are independent: chunks of them run on all cores, each chunk its own
  // seed, so the result does not depend on the thread count.
  constexpr uint64_t kChunk = 1000;
  const uint64_t chunks = (count + kChunk - 1) / kChunk;
  std::vector<felt::fuzz::Tally> tallies(chunks);
  std::vector<std::string> reports(chunks);
  struct None {};
  felt::PerThread<None> state;
  felt::for_each_batch(int64_t(chunks), 1, state, [&](None&, int64_t c, int64_t) {
    const uint64_t n = std::min(kChunk, count - uint64_t(c) * kChunk);
    const bool gradients = uint64_t(c) * kChunk < gradient_count;
    tallies[size_t(c)] = felt::fuzz::run_fuzz(seed * 7919 + uint64_t(c), n, reports[size_t(c)], 2, gradients);
  });
  uint64_t expressions = 0, failures = 0;
  std::string report;
  for (size_t c = 0; c < chunks; ++c) {
    expressions += tallies[c].expressions;
    failures += tallies[c].failures;
    if (report.size() < 20000) report += reports[c];
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s", report.c_str());
  std::printf(
      "felt_graph_fuzz: %llu expressions (seed %llu), 5 checks each (gradients on %llu), %llu failures, %.1f s\n",
      (unsigned long long)expressions, (unsigned long long)seed,
      (unsigned long long)std::min(gradient_count, expressions), (unsigned long long)failures, seconds);
  return failures ? 1 : 0;
}
