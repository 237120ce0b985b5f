// P3: a closed-form expression cached over 128^3 cells on one thread — FELT's cachewrite
// (the interpreter, and the compiled backend with its kernel already in the cache)
// against a hand-written C++ loop and, where libopenvdb-ax-dev is installed, OpenVDB AX
// writing the same expression into a dense 128^3 FloatGrid. P3s adds a product of three
// sines (libm calls dominate it). Every path's values are checked against the
// hand-written loop's before timing.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "field/compiled.h"
#include "field/evaluator.h"
#include "field/field.h"
#include "grid/cache.h"
#include "grid/grid_data.h"
#include "ratio.h"
#include "util/thread_count.h"

#ifdef FELT_BENCH_HAVE_AX
#include <openvdb/openvdb.h>
#include <openvdb_ax/ax.h>
#include <openvdb_ax/compiler/Compiler.h>
#include <openvdb_ax/compiler/VolumeExecutable.h>
#include <tbb/global_control.h>
#endif

namespace felt::bench {
namespace {

constexpr int kCells = 128;
constexpr float kH = 3.0f / kCells, kOrigin = -1.5f;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "benchmark self-check failed: %s\n", what);
    std::exit(1);
  }
}

// A torus and a sphere joined by a smooth minimum, as a density: sqrt, min/max and
// arithmetic — the shape of a modelling expression. With `waves`, displaced by
// 0.05 sin(10x) sin(10y) sin(10z).
float by_hand(float x, float y, float z, bool waves) {
  const float q = std::sqrt(x * x + z * z) - 0.6f;
  const float torus = std::sqrt(q * q + y * y) - 0.2f;
  const float sphere = std::sqrt(x * x + y * y + z * z) - 0.5f;
  const float h = std::min(std::max(0.5f + 0.5f * (torus - sphere) / 0.1f, 0.0f), 1.0f);
  float d = torus * (1 - h) + sphere * h - 0.1f * h * (1 - h);
  if (waves) d = d + 0.05f * (std::sin(10 * x) * std::sin(10 * y) * std::sin(10 * z));
  return std::min(std::max(-20 * d, 0.0f), 1.0f);
}

Field as_field(bool waves) {
  const Field p = identity(), x = component(p, 0), y = component(p, 1), z = component(p, 2);
  const Field q = sqrt(x * x + z * z) - Field(0.6f);
  const Field torus = sqrt(q * q + y * y) - Field(0.2f);
  const Field sphere = sqrt(x * x + y * y + z * z) - Field(0.5f);
  const Field h = clamp(Field(0.5f) + Field(0.5f) * (torus - sphere) / Field(0.1f), Field(0.0f), Field(1.0f));
  Field d = torus * (Field(1.0f) - h) + sphere * h - Field(0.1f) * h * (Field(1.0f) - h);
  if (waves) d = d + Field(0.05f) * (sin(Field(10.0f) * x) * sin(Field(10.0f) * y) * sin(Field(10.0f) * z));
  return clamp(Field(-20.0f) * d, Field(0.0f), Field(1.0f));
}

const Domain& domain() {
  static const Domain d({kOrigin, kOrigin, kOrigin}, {3, 3, 3}, {0, 0, 0}, {kH, kH, kH});
  return d;
}

// x fastest, as FELT's dense grids and a hand-written loop lay cells out.
void hand_written(std::vector<float>& out, bool waves) {
  size_t n = 0;
  for (int k = 0; k < kCells; ++k) {
    const float z = kOrigin + (float(k) + 0.5f) * kH;
    for (int j = 0; j < kCells; ++j) {
      const float y = kOrigin + (float(j) + 0.5f) * kH;
      for (int i = 0; i < kCells; ++i) out[n++] = by_hand(kOrigin + (float(i) + 0.5f) * kH, y, z, waves);
    }
  }
}

const std::vector<float>& reference(bool waves) {
  static std::vector<float> r[2];
  if (r[waves].empty()) r[waves].resize(size_t(kCells) * kCells * kCells), hand_written(r[waves], waves);
  return r[waves];
}

bool close(float a, float b) { return std::fabs(a - b) <= 1e-4f; }

void check_grid(const GridData& g, bool waves) {
  const std::vector<float>& r = reference(waves);
  size_t bad = 0;
  for (int k = 0; k < kCells; ++k)
    for (int j = 0; j < kCells; ++j)
      for (int i = 0; i < kCells; ++i) bad += !close(g.at(i, j, k), r[(size_t(k) * kCells + j) * kCells + i]);
  check(bad == 0, "P3: FELT's cache differs from the hand-written loop");
}

void P3_HandWritten(benchmark::State& state) {
  std::vector<float> out(size_t(kCells) * kCells * kCells);
  for (auto _ : state) {
    hand_written(out, state.range(0));
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kCells * kCells * kCells);
}

// FELT's cachewrite on one thread; range(1) = 1 forces the compiled backend (its kernel
// compiled before timing, so the run loads it from the cache as a second run would).
void P3_Felt(benchmark::State& state) {
  const bool waves = state.range(0), compiled = state.range(1);
  const Field f = as_field(waves);
  set_thread_count(1);
  set_backend(compiled ? Backend::Compiled : Backend::Interp);
  if (compiled) check(compile_kernel(compile({f})) != nullptr, "P3: no compiled kernel");
  check_grid(*sample_to_grid(f, domain()), waves);
  for (auto _ : state) {
    GridRef g = sample_to_grid(f, domain());
    benchmark::DoNotOptimize(g->data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kCells * kCells * kCells);
  set_backend(Backend::Auto);
  set_thread_count(0);
}

BENCHMARK(P3_HandWritten)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(P3_Felt)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond);

const RegisterRatio ratio_p3({"P3", "closed form over 128^3, one thread: FELT interpreter / hand-written C++ (time)",
                              "P3_Felt/0/0", "P3_HandWritten/0", "<= 0.83", 0.83, true});
const RegisterRatio ratio_p3c({"P3c", "the same, compiled backend (kernel cached) / hand-written C++ (time)",
                               "P3_Felt/0/1", "P3_HandWritten/0", "<= 0.83", 0.83, true});
const RegisterRatio ratio_p3s({"P3s", "with three sines: FELT interpreter / hand-written C++ (time)", "P3_Felt/1/0",
                               "P3_HandWritten/1", "reported", 1.0, true});
const RegisterRatio ratio_p3sc({"P3sc", "with three sines: compiled backend / hand-written C++ (time)", "P3_Felt/1/1",
                                "P3_HandWritten/1", "reported", 1.0, true});

#ifdef FELT_BENCH_HAVE_AX
// The same expression in AX; `getvoxelpws()` is the voxel's centre in world space.
std::string ax_code(bool waves) {
  return std::string(R"(
    vec3d p = getvoxelpws();
    float x = p.x; float y = p.y; float z = p.z;
    float q = sqrt(x * x + z * z) - 0.6f;
    float torus = sqrt(q * q + y * y) - 0.2f;
    float sphere = sqrt(x * x + y * y + z * z) - 0.5f;
    float h = min(max(0.5f + 0.5f * (torus - sphere) / 0.1f, 0.0f), 1.0f);
    float d = torus * (1.0f - h) + sphere * h - 0.1f * h * (1.0f - h);
  )") + (waves ? "d = d + 0.05f * (sin(10.0f * x) * sin(10.0f * y) * sin(10.0f * z));\n" : "") +
         "@density = min(max(-20.0f * d, 0.0f), 1.0f);\n";
}

// A dense 128^3 grid whose voxel (i, j, k) is FELT's cell (i, j, k).
openvdb::FloatGrid::Ptr ax_grid() {
  auto g = openvdb::FloatGrid::create(0.0f);
  g->setName("density");
  auto t = openvdb::math::Transform::createLinearTransform(kH);
  t->postTranslate(openvdb::Vec3d(kOrigin + 0.5 * kH));
  g->setTransform(t);
  g->denseFill(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(kCells - 1)), 0.0f, true);
  return g;
}

void P3_OpenVdbAx(benchmark::State& state) {
  const bool waves = state.range(0);
  openvdb::initialize();
  openvdb::ax::initialize();
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  const auto exe = openvdb::ax::Compiler::create()->compile<openvdb::ax::VolumeExecutable>(ax_code(waves));
  auto g = ax_grid();
  exe->execute(*g);
  const std::vector<float>& r = reference(waves);
  size_t bad = 0;
  auto acc = g->getConstAccessor();
  for (int k = 0; k < kCells; ++k)
    for (int j = 0; j < kCells; ++j)
      for (int i = 0; i < kCells; ++i) bad += !close(acc.getValue({i, j, k}), r[(size_t(k) * kCells + j) * kCells + i]);
  check(bad == 0, "P3: OpenVDB AX's grid differs from the hand-written loop");
  for (auto _ : state) {
    exe->execute(*g);
    benchmark::DoNotOptimize(g->tree().activeVoxelCount());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kCells * kCells * kCells);
}

BENCHMARK(P3_OpenVdbAx)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

const RegisterRatio ratio_p3ax({"P3ax", "closed form over 128^3, one thread: OpenVDB AX / FELT interpreter (speed-up)",
                                "P3_OpenVdbAx/0", "P3_Felt/0/0", ">= 3", 3.0, false});
const RegisterRatio ratio_p3axs({"P3axs", "with three sines: OpenVDB AX / FELT interpreter (speed-up)",
                                 "P3_OpenVdbAx/1", "P3_Felt/1/0", "reported", 1.0, false});
#endif

}  // namespace
}  // namespace felt::bench
