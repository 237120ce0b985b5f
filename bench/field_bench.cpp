// B1, B3, B4: the batch evaluator against hand-written C++, cachewrite scaling, and
// the cost of exact gradients, all on the pyroclastic sphere of ch. 3.3.1.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "field/eval_batch.h"
#include "grid/cache.h"
#include "math/hash_rng.h"
#include "noise/noise_fields.h"
#include "noise/noise_source.h"
#include "noise/perlin.h"
#include "noise/worley.h"
#include "ratio.h"
#include "util/parallel.h"

namespace felt::bench {
namespace {

constexpr float kRadius = 1.0f, kFreq = 1.0f, kJump = 2.0f, kRough = 0.5f;
constexpr int kOctaves = 4;
constexpr size_t kPoints = 1 << 16;

// R - |x| + |FS(x/|x|)| as FELT fields.
Field pyroclastic_sphere() {
  const Field x = identity();
  const Field fs = fractal_sum(perlin(), float(kOctaves), kFreq, kJump, kRough);
  return Field(kRadius) - length(x) + abs(compose(fs, normalize(x)));
}

// The same function written by hand, point by point, with the same noise kernel.
inline float pyroclastic_sphere_by_hand(const std::array<uint8_t, 512>& perm, float x, float y, float z) {
  const float r = std::sqrt(x * x + y * y + z * z);
  const float nx = x / r, ny = y / r, nz = z / r;
  float sum = 0, f = kFreq, amp = 1;
  for (int i = 0; i < kOctaves; ++i) {
    sum += amp * perlin_noise(perm, nx * f, ny * f, nz * f);
    f *= kJump;
    amp *= kRough;
  }
  return kRadius - r + std::fabs(sum);
}

struct Points {
  std::vector<float> x, y, z;
  Points() {
    for (uint32_t i = 0; i < kPoints; ++i) {
      x.push_back(-1.5f + 3 * unit_float(hash32(1, i, 0)));
      y.push_back(-1.5f + 3 * unit_float(hash32(1, i, 1)));
      z.push_back(-1.5f + 3 * unit_float(hash32(1, i, 2)));
    }
  }
};
const Points& points() {
  static const Points p;
  return p;
}

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "benchmark self-check failed: %s\n", what);
    std::exit(1);
  }
}

void B1_HandWritten(benchmark::State& state) {
  const Points& p = points();
  const auto& perm = perlin_reference_permutation();
  std::vector<float> out(kPoints);
  for (auto _ : state) {
    for (size_t i = 0; i < kPoints; ++i) out[i] = pyroclastic_sphere_by_hand(perm, p.x[i], p.y[i], p.z[i]);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kPoints));
}

void B1_FeltBatch(benchmark::State& state) {
  const Points& p = points();
  const Tape prog = compile({pyroclastic_sphere()});
  BatchEvaluator ev(prog);
  std::vector<float> out(kPoints);
  float* o = out.data();
  // The two must compute the same function before their speed means anything.
  ev.eval(p.x.data(), p.y.data(), p.z.data(), kPoints, &o);
  const auto& perm = perlin_reference_permutation();
  for (size_t i = 0; i < kPoints; ++i)
    check(std::fabs(out[i] - pyroclastic_sphere_by_hand(perm, p.x[i], p.y[i], p.z[i])) < 1e-5f, "B1 values differ");
  for (auto _ : state) {
    ev.eval(p.x.data(), p.y.data(), p.z.data(), kPoints, &o);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kPoints));
}

void B4_FeltGradient(benchmark::State& state) {
  const Points& p = points();
  const Tape prog = compile({grad(pyroclastic_sphere())});
  BatchEvaluator ev(prog);
  std::vector<float> gx(kPoints), gy(kPoints), gz(kPoints);
  float* o[3] = {gx.data(), gy.data(), gz.data()};
  // Check against central differences of the hand-written function, away from kinks.
  ev.eval(p.x.data(), p.y.data(), p.z.data(), kPoints, o);
  const auto& perm = perlin_reference_permutation();
  int agree = 0;
  for (size_t i = 0; i < 1000; ++i) {
    const float h = 1e-3f;
    const float d = (pyroclastic_sphere_by_hand(perm, p.x[i] + h, p.y[i], p.z[i]) -
                     pyroclastic_sphere_by_hand(perm, p.x[i] - h, p.y[i], p.z[i])) /
                    (2 * h);
    agree += std::fabs(d - gx[i]) < 2e-2f * (1 + std::fabs(d));
  }
  check(agree > 950, "B4 gradient disagrees with finite differences");
  for (auto _ : state) {
    ev.eval(p.x.data(), p.y.data(), p.z.data(), kPoints, o);
    benchmark::DoNotOptimize(gx.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kPoints));
}

void B3_Cachewrite(benchmark::State& state) {
  set_thread_count(int(state.range(0)));
  const Domain d({-1.5f, -1.5f, -1.5f}, {3, 3, 3}, {0, 0, 0}, {3.0f / 128, 3.0f / 128, 3.0f / 128});
  const Field f = pyroclastic_sphere();
  for (auto _ : state) {
    GridRef g = sample_to_grid(f, d);
    benchmark::DoNotOptimize(g->data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * d.cell_count());
  set_thread_count(0);
}

// N1: Perlin noise over batches of 128 points (the evaluator's) against the scalar
// kernel point by point, on the same points; the same bits are checked first.
void N1_PerlinScalar(benchmark::State& state) {
  const Points& p = points();
  const auto& perm = perlin_reference_permutation();
  std::vector<float> out(kPoints);
  for (auto _ : state) {
    for (size_t i = 0; i < kPoints; ++i) out[i] = perlin_noise(perm, 8 * p.x[i], 8 * p.y[i], 8 * p.z[i]);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kPoints));
}

void N1_PerlinBatch(benchmark::State& state) {
  const Points& p = points();
  const auto& perm = perlin_reference_permutation();
  const std::array<int32_t, 512> wide = perlin_pairs(perm);
  std::vector<float> x(kPoints), y(kPoints), z(kPoints), out(kPoints);
  for (size_t i = 0; i < kPoints; ++i) x[i] = 8 * p.x[i], y[i] = 8 * p.y[i], z[i] = 8 * p.z[i];
  perlin_noise_batch(perm, wide, x.data(), y.data(), z.data(), kPoints, out.data());
  for (size_t i = 0; i < kPoints; ++i) {
    const float one = perlin_noise(perm, x[i], y[i], z[i]);
    check(std::memcmp(&out[i], &one, sizeof one) == 0, "N1: the batch kernel's bits differ from the scalar kernel's");
  }
  for (auto _ : state) {
    for (size_t s = 0; s < kPoints; s += 128)
      perlin_noise_batch(perm, wide, x.data() + s, y.data() + s, z.data() + s, 128, out.data() + s);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kPoints));
}

// N2: Worley noise (values and gradients, as grad() asks for them) through the leaf's
// batches of 128 against the scalar search point by point; the same bits first.
void N2_WorleyScalar(benchmark::State& state) {
  const Points& p = points();
  std::vector<float> out(4 * kPoints);
  for (auto _ : state) {
    for (size_t i = 0; i < kPoints; ++i) worley_noise(5, 4 * p.x[i], 4 * p.y[i], 4 * p.z[i], 1, &out[4 * i]);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kPoints));
}

void N2_WorleyBatch(benchmark::State& state) {
  const Points& p = points();
  const auto source = NoiseSource::get(NoiseKind::Worley, 5);
  std::vector<float> x(kPoints), y(kPoints), z(kPoints), out(4 * kPoints);
  for (size_t i = 0; i < kPoints; ++i) x[i] = 4 * p.x[i], y[i] = 4 * p.y[i], z[i] = 4 * p.z[i];
  auto run = [&](size_t s, size_t n) {
    float* o[4] = {out.data() + s, out.data() + kPoints + s, out.data() + 2 * kPoints + s,
                   out.data() + 3 * kPoints + s};
    source->eval(1, x.data() + s, y.data() + s, z.data() + s, n, o);
  };
  run(0, kPoints);
  for (size_t i = 0; i < kPoints; ++i) {
    float one[4];
    worley_noise(5, x[i], y[i], z[i], 1, one);
    for (size_t c = 0; c < 4; ++c)
      check(std::memcmp(&out[c * kPoints + i], &one[c], sizeof(float)) == 0,
            "N2: the batch kernel's bits differ from the scalar search's");
  }
  for (auto _ : state) {
    for (size_t s = 0; s < kPoints; s += 128) run(s, std::min<size_t>(128, kPoints - s));
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kPoints));
}

BENCHMARK(N2_WorleyScalar)->Unit(benchmark::kMillisecond);
BENCHMARK(N2_WorleyBatch)->Unit(benchmark::kMillisecond);
BENCHMARK(N1_PerlinScalar)->Unit(benchmark::kMillisecond);
BENCHMARK(N1_PerlinBatch)->Unit(benchmark::kMillisecond);
BENCHMARK(B1_HandWritten)->Unit(benchmark::kMillisecond);
BENCHMARK(B1_FeltBatch)->Unit(benchmark::kMillisecond);
BENCHMARK(B4_FeltGradient)->Unit(benchmark::kMillisecond);
BENCHMARK(B3_Cachewrite)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

const RegisterRatio ratio_b1({"B1", "batch pyroclastic sphere / hand-written C++ (time)", "B1_FeltBatch",
                              "B1_HandWritten", "<= 1.5", 1.5, true});
const RegisterRatio ratio_b3({"B3", "cachewrite 128^3: 1 thread / 2 threads (speed-up)", "B3_Cachewrite/1/real_time",
                              "B3_Cachewrite/2/real_time", ">= 1.8", 1.8, false});
const RegisterRatio ratio_n1({"N1", "Perlin over batches of 128 / the scalar kernel (speed-up)", "N1_PerlinScalar",
                              "N1_PerlinBatch", ">= 3", 3.0, false});
const RegisterRatio ratio_n2({"N2", "Worley values and gradients over batches of 128 / the scalar search (speed-up)",
                              "N2_WorleyScalar", "N2_WorleyBatch", ">= 3", 3.0, false});
const RegisterRatio ratio_b4({"B4", "exact gradient / value of the same field (time)", "B4_FeltGradient",
                              "B1_FeltBatch", "<= 4", 4.0, true});

}  // namespace
}  // namespace felt::bench
