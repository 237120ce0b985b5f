// G1: gridless advection (eq. 7.4) through a sequence of cached velocity frames, as FELT
// builds and evaluates it, against a hand-written chain of trilinear lookups over the
// same grids. Items are samples times steps, so the rate reads as ns per step per sample.
// S1: a frame of SELMA-2 (lib/felt/selma.felt, BFECC) against a frame of SELMA at 100^3
// on Enright's flow, both run as FELT scripts.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "field/eval_batch.h"
#include "grid/cache.h"
#include "lang/driver.h"
#include "math/hash_rng.h"
#include "noise/noise_fields.h"
#include "ratio.h"

namespace felt::bench {
namespace {

constexpr int kFrames = 60, kChainCells = 48;
constexpr size_t kChainSamples = 1 << 14;
constexpr float kDt = 0.02f;

struct Sequence {
  Domain region =
      Domain::with_cells(Vec3(-1, -1, -1), Vec3(2, 2, 2), Vec3(0, 0, 0), {kChainCells, kChainCells, kChainCells});
  std::vector<GridRef> frames;  // velocity of frame f, cached
  std::vector<float> x, y, z;   // where the density is sampled
  Sequence() {
    for (int f = 0; f < kFrames; ++f) {
      const Field u = noisy_velocity(perlin(uint32_t(f)), Vec3(0.37f, 1.73f, 2.11f), Vec3(4.19f, 3.07f, 5.71f));
      frames.push_back(sample_to_grid(Field(2.0f) * compose(u, Field(1.5f) * identity()), region));
    }
    for (uint32_t i = 0; i < kChainSamples; ++i) {
      x.push_back(-0.9f + 1.8f * unit_float(hash32(3, i, 0)));
      y.push_back(-0.9f + 1.8f * unit_float(hash32(3, i, 1)));
      z.push_back(-0.9f + 1.8f * unit_float(hash32(3, i, 2)));
    }
  }
  // rho_{n+1} = rho_n(x - dt u_{n+1}(x)), from a sphere's level set.
  Field gridless() const {
    Field density = Field(0.5f) - length(identity());
    for (const GridRef& g : frames) density = advect(density, grid_field(g), Field(kDt));
    return density;
  }
};
const Sequence& sequence() {
  static const Sequence s;
  return s;
}

// The sampler's trilinear read of a vector grid on an axis-aligned domain, background 0.
inline void trilinear(const GridData& g, float px, float py, float pz, float out[3]) {
  const Domain::Affine& t = g.world_to_index();
  const float u = t.a.m[0][0] * px + t.b.x, v = t.a.m[1][1] * py + t.b.y, w = t.a.m[2][2] * pz + t.b.z;
  const int64_t nx = g.nx(), ny = g.ny(), nz = g.nz();
  if (!(u >= -0.5f && u <= float(nx) - 0.5f && v >= -0.5f && v <= float(ny) - 0.5f && w >= -0.5f &&
        w <= float(nz) - 0.5f)) {
    out[0] = out[1] = out[2] = 0;
    return;
  }
  const float cu = std::clamp(u, 0.0f, float(nx - 1)), cv = std::clamp(v, 0.0f, float(ny - 1)),
              cw = std::clamp(w, 0.0f, float(nz - 1));
  const int64_t i = std::min(int64_t(cu), nx - 2), j = std::min(int64_t(cv), ny - 2), k = std::min(int64_t(cw), nz - 2);
  const float fx = cu - float(i), fy = cv - float(j), fz = cw - float(k);
  const float* c = g.data() + ((k * ny + j) * nx + i) * 3;
  const int64_t sx = 3, sy = nx * 3, sz = nx * ny * 3;
  for (int q = 0; q < 3; ++q) {
    const float c00 = c[q] + fx * (c[q + sx] - c[q]);
    const float c10 = c[q + sy] + fx * (c[q + sy + sx] - c[q + sy]);
    const float c01 = c[q + sz] + fx * (c[q + sz + sx] - c[q + sz]);
    const float c11 = c[q + sz + sy] + fx * (c[q + sz + sy + sx] - c[q + sz + sy]);
    const float c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    out[q] = c0 + fz * (c1 - c0);
  }
}

// The chain by hand: trace back through the newest frame first, then read the sphere.
float gridless_by_hand(const Sequence& s, float x, float y, float z) {
  for (int f = kFrames - 1; f >= 0; --f) {
    float u[3];
    trilinear(*s.frames[size_t(f)], x, y, z, u);
    x -= kDt * u[0];
    y -= kDt * u[1];
    z -= kDt * u[2];
  }
  return 0.5f - std::sqrt(x * x + y * y + z * z);
}

void G1_HandWrittenChain(benchmark::State& state) {
  const Sequence& s = sequence();
  std::vector<float> out(kChainSamples);
  for (auto _ : state) {
    for (size_t i = 0; i < kChainSamples; ++i) out[i] = gridless_by_hand(s, s.x[i], s.y[i], s.z[i]);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kChainSamples) * kFrames);
}

void G1_FeltGridless(benchmark::State& state) {
  const Sequence& s = sequence();
  const Tape prog = compile({s.gridless()});
  BatchEvaluator ev(prog);
  std::vector<float> out(kChainSamples);
  float* o = out.data();
  ev.eval(s.x.data(), s.y.data(), s.z.data(), kChainSamples, &o);
  // The same chain, or the timing means nothing (and the flow must move the samples).
  float moved = 0;
  for (size_t i = 0; i < kChainSamples; ++i) {
    const float want = gridless_by_hand(s, s.x[i], s.y[i], s.z[i]);
    if (!(std::fabs(out[i] - want) <= 1e-5f)) {
      std::fprintf(stderr, "benchmark self-check failed: G1 chains differ at sample %zu (%g, %g)\n", i, out[i], want);
      std::exit(1);
    }
    moved = std::max(moved, std::fabs(want - (0.5f - std::sqrt(s.x[i] * s.x[i] + s.y[i] * s.y[i] + s.z[i] * s.z[i]))));
  }
  if (!(moved > 0.05f)) {
    std::fprintf(stderr, "benchmark self-check failed: G1 velocity moves nothing\n");
    std::exit(1);
  }
  for (auto _ : state) {
    ev.eval(s.x.data(), s.y.data(), s.z.data(), kChainSamples, &o);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kChainSamples) * kFrames);
}

BENCHMARK(G1_HandWrittenChain)->Unit(benchmark::kMillisecond);
BENCHMARK(G1_FeltGridless)->Unit(benchmark::kMillisecond);

const RegisterRatio ratio_g1({"G1",
                              "gridless 60-frame chain on cached velocities / hand-written trilinear chain (time)",
                              "G1_FeltGridless", "G1_HandWrittenChain", "<= 1.2", 1.2, true});

// ---- S1 -------------------------------------------------------------------------------

// Ten frames of a map through Enright's (cached) deformation flow at 100^3, a cell per
// step at its top speed; the velocity's caching and the script's start are outside the
// measure only approximately (about 0.1 s of 1-3 s).
std::string selma_frames(const std::string& call) {
  return R"(
domain region((0, 0, 0), (1, 1, 1), (0, 0, 0), 0.01);
float pi = 3.14159265;
scalarfield x = identity()[0];
scalarfield y = identity()[1];
scalarfield z = identity()[2];
vectorcache shapeCache(region);
cachewrite( shapeCache, (2 * sin(pi*x)^2 * sin(2*pi*y) * sin(2*pi*z), -sin(2*pi*x) * sin(pi*y)^2 * sin(2*pi*z),
                         -sin(2*pi*x) * sin(2*pi*y) * sin(pi*z)^2) );
vectorfield u = cacheread(shapeCache);
float dt = 0.005;
vectorfield X = identity();
for (int step = 0; step < 10; step++) X = )" +
         call + R"(;
print(evaluate(X, (0.35, 0.35, 0.35)));
)";
}

void run_frames(benchmark::State& state, const std::string& call) {
  const std::string text = selma_frames(call);
  for (auto _ : state) {
    std::ostringstream out, err;
    if (lang::run_script_text("selma_bench.felt", text, {}, out, err) != 0) {
      std::fprintf(stderr, "benchmark self-check failed: %s\n", err.str().c_str());
      std::exit(1);
    }
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * 10 * 1000000);
}

void S1_Selma(benchmark::State& state) { run_frames(state, "selma(X, advect(u, u, 0.5 * dt), dt, region)"); }
void S1_Selma2(benchmark::State& state) { run_frames(state, "selma2(X, u, dt, region)"); }

BENCHMARK(S1_Selma)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(S1_Selma2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

const RegisterRatio ratio_s1({"S1", "10 frames of selma2 (BFECC) / 10 of selma, 100^3 (time)",
                              "S1_Selma2/iterations:3/real_time", "S1_Selma/iterations:3/real_time", "<= 4", 4.0,
                              true});

}  // namespace
}  // namespace felt::bench
