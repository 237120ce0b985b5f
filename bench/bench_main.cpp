// Runs the benchmarks, then prints each FELT-vs-baseline ratio against its goal.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "ratio.h"

namespace felt::bench {

std::vector<RatioSpec>& ratio_specs() {
  static std::vector<RatioSpec> specs;
  return specs;
}

namespace {

// Keeps the real time per iteration of every repetition while printing as usual;
// ratios use the median over repetitions (--benchmark_repetitions=N), which shrugs
// off the noisy neighbours of a shared machine.
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration && r.iterations > 0)
        samples_[r.run_name.str()].push_back(r.real_accumulated_time / double(r.iterations));
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> seconds() const {
    std::map<std::string, double> median;
    for (auto [name, v] : samples_) {
      std::sort(v.begin(), v.end());
      median[name] = v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
    }
    return median;
  }

 private:
  std::map<std::string, std::vector<double>> samples_;
};

}  // namespace
}  // namespace felt::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  felt::bench::CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto t = reporter.seconds();
  std::printf("\n%-4s %-62s %8s  %-8s %s\n", "id", "ratio", "value", "goal", "met");
  for (const auto& s : felt::bench::ratio_specs()) {
    // "=0.271": a peer's measured figure in seconds, not a benchmark of this run.
    auto seconds_of = [&](const std::string& name) -> double {
      if (!name.empty() && name[0] == '=') return std::strtod(name.c_str() + 1, nullptr);
      auto it = t.find(name);
      return it == t.end() ? -1.0 : it->second;
    };
    const double n = seconds_of(s.numerator), d = seconds_of(s.denominator);
    if (n < 0 || d < 0) continue;  // filtered out
    const double ratio = n / d;
    const bool met = s.lower_is_better ? ratio <= s.goal_value : ratio >= s.goal_value;
    std::printf("%-4s %-62s %8.3f  %-8s %s\n", s.id.c_str(), s.what.c_str(), ratio, s.goal.c_str(), met ? "yes" : "NO");
  }
  benchmark::Shutdown();
  return 0;
}
