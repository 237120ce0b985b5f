// K1-K4: the compiled backend (field/compiled.h) against the interpreter, one thread,
// on the same points: arithmetic-heavy tapes (K1: the CSG union of 200 shapes, 3310
// instructions; K3: two nacelle steps of ch. 4 between two linked tori and a sphere; K4:
// the library's eigenvalues of the symmetric gradient of an analytic velocity) and a
// leaf-heavy one (K2: the pyroclastic sphere, four octaves of Perlin noise). Kernels are compiled (or loaded from the
// cache) before timing; their results are checked against the interpreter's first.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "field/compiled.h"
#include "field/eval_batch.h"
#include "lang/driver.h"
#include "math/hash_rng.h"
#include "noise/noise_fields.h"
#include "ratio.h"

namespace felt::bench {

Field csg_union_density(int primitives = 200);  // csg_bench.cpp

namespace {

constexpr size_t kPoints = 1 << 16;

struct Case {
  Tape tape;
  std::shared_ptr<const CompiledKernel> kernel;
  std::vector<float> x, y, z, out;
  std::vector<float*> outs;  // one array per output component
  explicit Case(const Field& f) : tape(compile({f})), out(kPoints * tape.output_count()) {
    for (uint32_t i = 0; i < kPoints; ++i) {
      x.push_back(-1.1f + 2.2f * unit_float(hash32(9, i, 0)));
      y.push_back(-1.1f + 2.2f * unit_float(hash32(9, i, 1)));
      z.push_back(-1.1f + 2.2f * unit_float(hash32(9, i, 2)));
    }
    for (size_t k = 0; k < tape.output_count(); ++k) outs.push_back(out.data() + k * kPoints);
    std::string why;
    kernel = compile_kernel(tape, &why);
    if (!kernel) {
      std::fprintf(stderr, "benchmark self-check failed: no kernel: %s\n", why.c_str());
      std::exit(1);
    }
    BatchEvaluator(tape).eval(x.data(), y.data(), z.data(), kPoints, outs.data());
    const std::vector<float> a = out;
    make_compiled_evaluator(tape, kernel)->eval(x.data(), y.data(), z.data(), kPoints, outs.data());
    for (size_t i = 0; i < out.size(); ++i)
      if (std::memcmp(&a[i], &out[i], sizeof(float)) != 0 && !(std::isnan(a[i]) && std::isnan(out[i]))) {
        std::fprintf(stderr, "benchmark self-check failed: the kernel's bits differ from the interpreter's\n");
        std::exit(1);
      }
  }
  void run(PointEvaluator& ev, benchmark::State& state) {
    for (auto _ : state) {
      ev.eval(x.data(), y.data(), z.data(), kPoints, outs.data());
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

// The value of a script's last expression, as a field.
Field script_field(const char* text) {
  lang::ScriptOptions options;
  lang::TypedValue result;
  options.last_value = &result;
  std::ostringstream out, err;
  if (lang::run_script_text("compiled_bench.felt", text, options, out, err) != 0) {
    std::fprintf(stderr, "benchmark self-check failed: %s\n", err.str().c_str());
    std::exit(1);
  }
  return result.value.as_field();
}

Case& nacelle() {
  static Case c(script_field(R"(
    scalarfield object = max(torus((0, 0, 0), (0, 0, 1), 0.8, 0.22), torus((0.8, 0, 0), (0, 1, 0), 0.8, 0.22));
    scalarfield reference = sphere((0.1, 0, 0), 1.2);
    compose(reference, nacelle(object, reference, 2));
  )"));
  return c;
}
Case& eigen() {
  static Case c(script_field(R"(
    vectorfield p = identity();
    vectorfield u = (sin(2 * p[1]) * p[2], cos(3 * p[2]) + p[0] * p[1], p[0] * p[0] - sin(p[1]));
    eigenvalues(0.5 * (grad(u) + transpose(grad(u))));
  )"));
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

void K3_Interpreter(benchmark::State& state) {
  BatchEvaluator ev(nacelle().tape);
  nacelle().run(ev, state);
}
void K3_Compiled(benchmark::State& state) {
  nacelle().run(*make_compiled_evaluator(nacelle().tape, nacelle().kernel), state);
}
void K4_Interpreter(benchmark::State& state) {
  BatchEvaluator ev(eigen().tape);
  eigen().run(ev, state);
}
void K4_Compiled(benchmark::State& state) {
  eigen().run(*make_compiled_evaluator(eigen().tape, eigen().kernel), state);
}

// KC: the latency of compile_kernel on a tape of about 1000 instructions (a union of 60
// of K1's shapes), cold (an empty cache: the compiler runs) and warm (a new process's
// first call: the object loads from the disk cache).
struct ScratchCache {
  std::string dir;
  ScratchCache() {
    char t[] = "/tmp/felt-bench-kernels-XXXXXX";
    dir = mkdtemp(t);
    setenv("FELT_KERNEL_CACHE", dir.c_str(), 1);
  }
  ~ScratchCache() {
    unsetenv("FELT_KERNEL_CACHE");
    std::filesystem::remove_all(dir);
  }
};

const Tape& thousand() {
  static const Tape t = compile({csg_union_density(60)});
  return t;
}

void KC_CompileCold(benchmark::State& state) {
  state.counters["instructions"] = double(thousand().code.size());
  for (auto _ : state) {
    state.PauseTiming();
    ScratchCache cache;
    detail::forget_loaded_kernels();
    state.ResumeTiming();
    benchmark::DoNotOptimize(compile_kernel(thousand()));
  }
}

void KC_LoadWarm(benchmark::State& state) {
  ScratchCache cache;
  compile_kernel(thousand());
  for (auto _ : state) {
    detail::forget_loaded_kernels();
    benchmark::DoNotOptimize(compile_kernel(thousand()));
  }
}

BENCHMARK(KC_CompileCold)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK(KC_LoadWarm)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK(K1_Interpreter)->Unit(benchmark::kMillisecond);
BENCHMARK(K1_Compiled)->Unit(benchmark::kMillisecond);
BENCHMARK(K2_Interpreter)->Unit(benchmark::kMillisecond);
BENCHMARK(K2_Compiled)->Unit(benchmark::kMillisecond);

const RegisterRatio ratio_k1({"K1", "CSG union of 200 (3310 instr.), 2^16 points: interpreter / compiled (speed-up)",
                              "K1_Interpreter", "K1_Compiled", ">= 2", 2.0, false});
BENCHMARK(K3_Interpreter)->Unit(benchmark::kMillisecond);
BENCHMARK(K3_Compiled)->Unit(benchmark::kMillisecond);
BENCHMARK(K4_Interpreter)->Unit(benchmark::kMillisecond);
BENCHMARK(K4_Compiled)->Unit(benchmark::kMillisecond);

const RegisterRatio ratio_k3({"K3", "two nacelle steps (tori to a sphere), 2^16 points: interpreter / compiled",
                              "K3_Interpreter", "K3_Compiled", ">= 2", 2.0, false});
const RegisterRatio ratio_k4({"K4", "eigenvalues of a symmetric gradient, 2^16 points: interpreter / compiled",
                              "K4_Interpreter", "K4_Compiled", ">= 2", 2.0, false});
const RegisterRatio ratio_k2({"K2", "pyroclastic sphere (Perlin leaves), 2^16 points: interpreter / compiled",
                              "K2_Interpreter", "K2_Compiled", "reported", 1.0, false});

}  // namespace
}  // namespace felt::bench
