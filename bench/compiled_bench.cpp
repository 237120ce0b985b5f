// K1, K2: the compiled backend (field/compiled.h) against the interpreter, one thread,
// on the same points: an arithmetic-heavy tape (K1: the CSG union of 200 shapes, 3310
// instructions) and a leaf-heavy one (K2: the pyroclastic sphere, four octaves of
// Perlin noise). Kernels are compiled (or loaded from the cache) before timing; their
// results are checked against the interpreter's first.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "field/compiled.h"
#include "field/eval_batch.h"
#include "math/hash_rng.h"
#include "noise/noise_fields.h"
#include "ratio.h"

namespace felt::bench {

Field csg_union_density();  // csg_bench.cpp

namespace {

constexpr size_t kPoints = 1 << 16;

struct Case {
  Tape tape;
  std::shared_ptr<const CompiledKernel> kernel;
  std::vector<float> x, y, z, out;
  explicit Case(const Field& f) : tape(compile({f})), out(kPoints) {
    for (uint32_t i = 0; i < kPoints; ++i) {
      x.push_back(-1.1f + 2.2f * unit_float(hash32(9, i, 0)));
      y.push_back(-1.1f + 2.2f * unit_float(hash32(9, i, 1)));
      z.push_back(-1.1f + 2.2f * unit_float(hash32(9, i, 2)));
    }
    std::string why;
    kernel = compile_kernel(tape, &why);
    if (!kernel) {
      std::fprintf(stderr, "benchmark self-check failed: no kernel: %s\n", why.c_str());
      std::exit(1);
    }
    std::vector<float> a(kPoints), b(kPoints);
    float* pa = a.data();
    float* pb = b.data();
    BatchEvaluator(tape).eval(x.data(), y.data(), z.data(), kPoints, &pa);
    make_compiled_evaluator(tape, kernel)->eval(x.data(), y.data(), z.data(), kPoints, &pb);
    for (size_t i = 0; i < kPoints; ++i)
      if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0 && !(std::isnan(a[i]) && std::isnan(b[i]))) {
        std::fprintf(stderr, "benchmark self-check failed: the kernel's bits differ from the interpreter's\n");
        std::exit(1);
      }
  }
  void run(PointEvaluator& ev, benchmark::State& state) {
    float* o = out.data();
    for (auto _ : state) {
      ev.eval(x.data(), y.data(), z.data(), kPoints, &o);
      benchmark::DoNotOptimize(out.data());
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kPoints));
  }
};

Case& csg() {
  static Case c(csg_union_density());
  return c;
}
Case& pyroclastic() {
  const Field x = identity();
  static Case c(Field(1.0f) - length(x) + abs(compose(fractal_sum(perlin(), 4, 1, 2, 0.5f), normalize(x))));
  return c;
}

void K1_Interpreter(benchmark::State& state) {
  BatchEvaluator ev(csg().tape);
  csg().run(ev, state);
}
void K1_Compiled(benchmark::State& state) { csg().run(*make_compiled_evaluator(csg().tape, csg().kernel), state); }
void K2_Interpreter(benchmark::State& state) {
  BatchEvaluator ev(pyroclastic().tape);
  pyroclastic().run(ev, state);
}
void K2_Compiled(benchmark::State& state) {
  pyroclastic().run(*make_compiled_evaluator(pyroclastic().tape, pyroclastic().kernel), state);
}

BENCHMARK(K1_Interpreter)->Unit(benchmark::kMillisecond);
BENCHMARK(K1_Compiled)->Unit(benchmark::kMillisecond);
BENCHMARK(K2_Interpreter)->Unit(benchmark::kMillisecond);
BENCHMARK(K2_Compiled)->Unit(benchmark::kMillisecond);

const RegisterRatio ratio_k1({"K1", "CSG union of 200 (3310 instr.), 2^16 points: interpreter / compiled (speed-up)",
                              "K1_Interpreter", "K1_Compiled", ">= 2", 2.0, false});
const RegisterRatio ratio_k2({"K2", "pyroclastic sphere (Perlin leaves), 2^16 points: interpreter / compiled",
                              "K2_Interpreter", "K2_Compiled", "reported", 1.0, false});

}  // namespace
}  // namespace felt::bench
