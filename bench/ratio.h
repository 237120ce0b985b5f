// Pairs of benchmarks (a FELT path and its baseline) whose time ratio bench_main
// prints after the run, with the goal it is measured against.
#pragma once

#include <string>
#include <vector>

namespace felt::bench {

struct RatioSpec {
  std::string id;         // "B1"
  std::string what;       // one line
  std::string numerator;  // benchmark names, as registered
  std::string denominator;
  std::string goal;  // e.g. "<= 1.5"
  double goal_value;
  bool lower_is_better;  // the ratio should be below goal_value
};

// Registered at static-initialisation time by the benchmark files.
std::vector<RatioSpec>& ratio_specs();
struct RegisterRatio {
  explicit RegisterRatio(RatioSpec s) { ratio_specs().push_back(std::move(s)); }
};

}  // namespace felt::bench
