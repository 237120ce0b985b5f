// X1, X2: region pruning (field/prune.h) on a CSG-heavy scene, a union of 100 spheres
// and 100 boxes as a dense medium: cached at 128^3 (X1) and rendered (X2), each with
// pruning against the same work on the full tape. The bits are checked equal first.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "field/evaluator.h"
#include "field/prune.h"
#include "grid/brick_plan.h"
#include "grid/cache.h"
#include "math/hash_rng.h"
#include "ratio.h"
#include "render/renderer.h"
#include "util/parallel.h"

namespace felt::bench {
namespace {

// min over the primitives, as a script's loop `u = min(u, shape)` builds it.
Field csg_union(int primitives) {
  const Field x = identity();
  Field u;
  for (int i = 0; i < primitives; ++i) {
    auto r = [&](uint32_t k, float lo, float hi) { return lo + (hi - lo) * unit_float(hash32(7, uint32_t(i), k)); };
    const Field c(Vec3(r(0, -0.9f, 0.9f), r(1, -0.9f, 0.9f), r(2, -0.9f, 0.9f)));
    Field shape;
    if (i % 2 == 0) {
      shape = length(x - c) - Field(r(3, 0.04f, 0.12f));
    } else {  // a box's bound: the largest of the slabs' distances
      const Field d = x - c;
      auto slab = [&](int a) { return abs(component(d, a)) - Field(r(3 + uint32_t(a), 0.03f, 0.1f)); };
      shape = max(max(slab(0), slab(1)), slab(2));
    }
    u = i == 0 ? shape : min(u, shape);
  }
  return u;
}

Field csg_density() { return Field(30.0f) * clamp(Field(-40.0f) * csg_union(200), Field(0.0f), Field(1.0f)); }

}  // namespace

// For compiled_bench.cpp: the density over the union of the first `primitives` shapes.
Field csg_union_density(int primitives) {
  return Field(30.0f) * clamp(Field(-40.0f) * csg_union(primitives), Field(0.0f), Field(1.0f));
}

namespace {

const Domain& csg_domain() {
  static const Domain d({-1.1f, -1.1f, -1.1f}, {2.2f, 2.2f, 2.2f}, {0, 0, 0}, {2.2f / 128, 2.2f / 128, 2.2f / 128});
  return d;
}

void fail(const char* what) {
  std::fprintf(stderr, "benchmark self-check failed: %s\n", what);
  std::exit(1);
}

GridRef cache_csg(bool prune) {
  set_pruning_enabled(prune);
  GridOptions dense;
  dense.storage = Storage::Dense;
  GridRef g = sample_to_grid(csg_density(), csg_domain(), 0.0f, Outside::Background, dense);
  set_pruning_enabled(true);
  return g;
}

// range(0): 0 runs both sides on the interpreter (what pruning alone is worth), 1 lets
// FELT_BACKEND=auto choose (a long full tape over many points is compiled).
struct BackendOf {
  explicit BackendOf(const benchmark::State& state) { set_backend(state.range(0) ? Backend::Auto : Backend::Interp); }
  ~BackendOf() { set_backend(Backend::Auto); }
};

void X1_CachewriteFullTape(benchmark::State& state) {
  const BackendOf backend(state);
  for (auto _ : state) benchmark::DoNotOptimize(cache_csg(false)->data());
}

void X1_CachewritePruned(benchmark::State& state) {
  const BackendOf backend(state);
  const GridRef a = cache_csg(true), b = cache_csg(false);
  if (std::memcmp(a->data(), b->data(), size_t(csg_domain().cell_count()) * sizeof(float)) != 0)
    fail("X1: pruned tapes cached different bits");
  for (auto _ : state) benchmark::DoNotOptimize(cache_csg(true)->data());
}

// Where X1's time goes: lowering the field to its tape, and the brick plan alone
// (interval bounds of the regions, coarse to fine, and with pruning their tapes), with
// the plan's counts: bricks to evaluate, the pruned tapes built, and the instructions a
// brick's tape has on average.
void X1_Compile(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(compile({csg_density()}).code.size());
}

void X1_Plan(benchmark::State& state) {
  const Tape t = compile({csg_density()});
  set_pruning_enabled(state.range(0) != 0);
  BrickPlan plan;
  for (auto _ : state) {
    plan = plan_bricks(t, csg_domain(), 1, ValueClamp{});
    benchmark::DoNotOptimize(plan.evaluate.data());
  }
  set_pruning_enabled(true);
  double instructions = 0;
  for (int64_t b = 0; b < plan.bricks(); ++b)
    if (plan.evaluate[size_t(b)])
      instructions += double((plan.tape[size_t(b)] ? *plan.tape[size_t(b)] : t).code.size());
  state.counters["bricks"] = double(plan.evaluated);
  state.counters["tapes"] = plan.pruned ? double(plan.pruned->size()) : 0;
  state.counters["instr_per_brick"] = instructions / double(std::max<int64_t>(plan.evaluated, 1));
}

Image render_csg(bool prune) {
  set_pruning_enabled(prune);
  RenderInputs in;
  in.density = csg_density();
  in.emission = Field(Vec3(0.2f, 0.18f, 0.15f));
  RenderSettings s;
  s.bounds = csg_domain();
  s.step = 0.01f;
  s.shadows = Shadows::Grid;
  s.shadow_resolution = 32;
  Light sun;
  sun.direction = normalize(Vec3(-1, -0.8f, -0.6f));
  const Camera cam = Camera::perspective({0.3f, 0.4f, 3.6f}, {0, 0, 0}, {0, 1, 0}, 40, 160, 120);
  Image img = render(cam, in, {sun}, s);
  set_pruning_enabled(true);
  return img;
}

void X2_RenderFullTape(benchmark::State& state) {
  const BackendOf backend(state);
  for (auto _ : state) benchmark::DoNotOptimize(render_csg(false).rgba.data());
}

void X2_RenderPruned(benchmark::State& state) {
  const BackendOf backend(state);
  const Image a = render_csg(true), b = render_csg(false);
  if (a.rgba != b.rgba) fail("X2: pruned tapes rendered different bits");
  for (auto _ : state) benchmark::DoNotOptimize(render_csg(true).rgba.data());
}

BENCHMARK(X1_CachewriteFullTape)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(X1_CachewritePruned)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(X1_Compile)->Unit(benchmark::kMillisecond);
BENCHMARK(X1_Plan)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(X2_RenderFullTape)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(X2_RenderPruned)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

const RegisterRatio ratio_x1({"X1",
                              "CSG union of 200 cached at 128^3, interpreter: full tape / pruned tapes (speed-up)",
                              "X1_CachewriteFullTape/0/real_time", "X1_CachewritePruned/0/real_time", ">= 10", 10.0,
                              false});
const RegisterRatio ratio_x2({"X2", "CSG union of 200 rendered 160x120, interpreter: full tape / pruned tapes",
                              "X2_RenderFullTape/0/real_time", "X2_RenderPruned/0/real_time", ">= 10", 10.0, false});
const RegisterRatio ratio_x1a({"X1a", "the same cached, backend auto: full tape / pruned tapes",
                               "X1_CachewriteFullTape/1/real_time", "X1_CachewritePruned/1/real_time", "reported", 1.0,
                               false});
const RegisterRatio ratio_x2a({"X2a", "the same rendered, backend auto: full tape / pruned tapes",
                               "X2_RenderFullTape/1/real_time", "X2_RenderPruned/1/real_time", "reported", 1.0, false});
const RegisterRatio ratio_x2c({"X2c", "the render, pruned: interpreter / backend auto (speed-up)",
                               "X2_RenderPruned/0/real_time", "X2_RenderPruned/1/real_time", "reported", 1.0, false});

}  // namespace
}  // namespace felt::bench
