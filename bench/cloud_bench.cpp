// C1: evaluation cost of a 3-layer procedural cumulo (eq. 3.5) against the gridded-layer
// form of ch. 3.3.3, both written in FELT with the standard library and sampled into a
// cache of the same output resolution. The gridded form pays for one cache per layer
// and then reads each layer's level set by interpolation.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "lang/driver.h"
#include "ratio.h"

namespace felt::bench {
namespace {

// `form` is "" (procedural) or ", doms" (gridded); `tail` runs after the output cache.
std::string cumulo_script(const std::string& form, const std::string& tail = "") {
  return R"(
domain d((-1.6, -1.6, -1.6), (3.2, 3.2, 3.2), (0, 0, 0), 0.08);   // 40^3 output cells
scalarfield base = sphere((0, 0, 0), 1);
scalarfield[] layers = NoiseLayers(perlin(3), 3, scalarfield(0.35), scalarfield(2.2), scalarfield(1.5),
                                    scalarfield(0.5));
domain[] doms;
for (int i = 0; i < 3; i++) doms[i] = d;
scalarcache out(d);
cachewrite(out, cumulo(base, layers, 4)" +
         form + R"());
)" + tail;
}

void run(const std::string& text, std::string* printed = nullptr) {
  std::ostringstream out, err;
  if (lang::run_script_text("c1.felt", text, {}, out, err) != 0) {
    std::fprintf(stderr, "benchmark script failed:\n%s\n", err.str().c_str());
    std::exit(1);
  }
  if (printed) *printed = out.str();
}

// Before timing: the two forms agree within interpolation error near the surface.
void check_forms_agree() {
  static bool done = false;
  if (done) return;
  done = true;
  std::string printed;
  run(cumulo_script("", R"(
scalarcache grid(d);
cachewrite(grid, cumulo(base, layers, 4, doms));
scalarfield diff = abs(cacheread(out) - cacheread(grid));
scalarfield procedural = cacheread(out);
float worst = 0;
int near = 0;
for (int i = 0; i < 12; i++) for (int j = 0; j < 12; j++) for (int k = 0; k < 12; k++) {
    vector p = (-1.43 + 0.26 * i, -1.41 + 0.26 * j, -1.37 + 0.26 * k);
    if (abs(evaluate(procedural, p)) < 0.2) { near++; worst = max(worst, evaluate(diff, p)); }
}
print(near, worst);
)"),
      &printed);
  int near = 0;
  double worst = 1;
  std::sscanf(printed.c_str(), "%d %lf", &near, &worst);
  if (near < 50 || !(worst < 0.15)) {
    std::fprintf(stderr, "benchmark self-check failed: C1 forms differ near the surface: %s\n", printed.c_str());
    std::exit(1);
  }
  std::fprintf(stderr, "C1 self-check: %d probes near the surface, forms differ by at most %.4f\n", near, worst);
}

void C1_ProceduralCumulo(benchmark::State& state) {
  check_forms_agree();
  const std::string text = cumulo_script("");
  for (auto _ : state) run(text);
}

void C1_GriddedCumulo(benchmark::State& state) {
  check_forms_agree();
  const std::string text = cumulo_script(", doms");
  for (auto _ : state) run(text);
}

// Real time: the work runs on the pool's threads, not the calling one.
BENCHMARK(C1_ProceduralCumulo)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(C1_GriddedCumulo)->Unit(benchmark::kMillisecond)->UseRealTime();

const RegisterRatio ratio_c1({"C1", "3-layer cumulo into 40^3: gridded layers / procedural (time)",
                              "C1_GriddedCumulo/real_time", "C1_ProceduralCumulo/real_time", "< 1", 1.0, true});

}  // namespace
}  // namespace felt::bench
