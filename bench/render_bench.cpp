// R1: samples/s of the renderer on a dense 128^3 cached density against a hand-written
// march over the same array (same camera, bounds, steps, trilinear kernel and update).
// R2: the renderer's share of time in field evaluation, reported as a counter.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "grid/cache.h"
#include "grid/sampler.h"
#include "noise/noise_fields.h"
#include "ratio.h"
#include "render/renderer.h"
#include "util/parallel.h"

namespace felt::bench {
namespace {

struct Scene {
  Domain bounds{{-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {2.0f / 128, 2.0f / 128, 2.0f / 128}};
  GridRef grid;
  Camera camera = Camera::perspective({0.3f, 0.4f, 3.5f}, {0, 0, 0}, {0, 1, 0}, 40, 192, 144);
  float step = 2.0f / 128;
  Scene() {
    const Field x = identity();
    grid = sample_to_grid(
        Field(3.0f) * clamp(Field(0.8f) - length(x) + Field(0.3f) * abs(fractal_sum(perlin(), 3, 2, 2, 0.5f)),
                            Field(0.0f), Field(1.0f)),
        bounds);
  }
};
const Scene& scene() {
  static const Scene s;
  return s;
}

// The same march written directly: constant sampling, emission only, one thread.
Image hand_march(const Scene& sc, uint64_t& samples) {
  const Camera& cam = sc.camera;
  Image img;
  img.width = cam.width();
  img.height = cam.height();
  img.rgba.assign(size_t(img.width) * size_t(img.height) * 4, 0.0f);
  const float kappa = 1;
  const Vec3 ce(0.8f, 0.7f, 0.6f);
  samples = 0;
  for (int py = 0; py < img.height; ++py)
    for (int px = 0; px < img.width; ++px) {
      const Ray r = cam.ray(float(px) + 0.5f, float(py) + 0.5f);
      float t0, t1;
      if (!intersect(sc.bounds, r, t0, t1) || !(t1 > t0)) continue;
      float T = 1;
      Vec3 L;
      for (int k = 0;; ++k) {
        const float s = t0 + float(k) * sc.step;
        if (s >= t1 || T < 1e-3f) break;
        const float len = std::min(sc.step, t1 - s);
        const Vec3 p = r.origin + r.direction * s;
        float rho;
        float* o = &rho;
        sample_grid(*sc.grid, Interpolation::Linear, 0, &p.x, &p.y, &p.z, 1, &o);
        ++samples;
        rho = std::max(0.0f, rho);
        if (rho > 0) {
          const float x = kappa * rho * len;
          L += ce * (T * float(-std::expm1(-double(x)) / kappa));
          T *= std::exp(-x);
        }
      }
      float* out = img.pixel(px, py);
      out[0] = L.x;
      out[1] = L.y;
      out[2] = L.z;
      out[3] = 1 - T;
    }
  return img;
}

// R1 compares the march itself, so it marches every step as the baseline does; R3
// measures what skipping empty space saves when the bounds are loose around the cloud.
Image felt_render(const Scene& sc, RenderStats& stats, bool skip_empty = false, const Domain* bounds = nullptr) {
  RenderInputs in;
  in.density = grid_field(sc.grid);
  in.emission = Field(Vec3(0.8f, 0.7f, 0.6f));
  RenderSettings s;
  s.bounds = bounds ? *bounds : sc.bounds;
  s.step = sc.step;
  s.skip_empty = skip_empty;
  return render(sc.camera, in, {}, s, &stats);
}

void R1_HandWrittenMarch(benchmark::State& state) {
  const Scene& sc = scene();
  uint64_t samples = 0;
  for (auto _ : state) {
    Image img = hand_march(sc, samples);
    benchmark::DoNotOptimize(img.rgba.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations() * samples));
}

void R1_FeltRender(benchmark::State& state) {
  const Scene& sc = scene();
  set_thread_count(1);  // per-core throughput, like the baseline
  RenderStats stats;
  {
    uint64_t hs = 0;
    const Image a = felt_render(sc, stats), b = hand_march(sc, hs);
    for (size_t i = 0; i < a.rgba.size(); ++i)
      if (std::fabs(a.rgba[i] - b.rgba[i]) > 1e-4f) {
        std::fprintf(stderr, "benchmark self-check failed: R1 pixel value %zu differs: %g vs %g\n", i,
                     double(a.rgba[i]), double(b.rgba[i]));
        std::exit(1);
      }
  }
  double field = 0, total = 0;
  uint64_t samples = 0;
  for (auto _ : state) {
    stats = {};
    Image img = felt_render(sc, stats);
    benchmark::DoNotOptimize(img.rgba.data());
    field += stats.field_seconds;
    total += stats.seconds;
    samples = stats.samples;
  }
  set_thread_count(0);
  state.SetItemsProcessed(int64_t(state.iterations() * samples));
  state.counters["R2_field_share"] = field / total;
}

BENCHMARK(R1_HandWrittenMarch)->Unit(benchmark::kMillisecond);
BENCHMARK(R1_FeltRender)->Unit(benchmark::kMillisecond);

// The R1 cloud inside bounds three times wider per axis (27x the volume), 2 threads.
const Domain& loose_bounds() {
  static const Domain d({-3, -3, -3}, {6, 6, 6}, {0, 0, 0}, {0.1f, 0.1f, 0.1f});
  return d;
}

void R3_Render(benchmark::State& state) {
  const Scene& sc = scene();
  const bool skip = state.range(0) != 0;
  RenderStats stats;
  {
    RenderStats a, b;
    const Image x = felt_render(sc, a, true, &loose_bounds()), y = felt_render(sc, b, false, &loose_bounds());
    if (std::memcmp(x.rgba.data(), y.rgba.data(), x.rgba.size() * sizeof(float)) != 0) {
      std::fprintf(stderr, "benchmark self-check failed: R3 skipping empty space changed the image\n");
      std::exit(1);
    }
  }
  for (auto _ : state) {
    stats = {};
    Image img = felt_render(sc, stats, skip, &loose_bounds());
    benchmark::DoNotOptimize(img.rgba.data());
  }
  state.counters["empty"] = stats.empty_fraction;
  state.counters["Msamples"] = double(stats.samples) * 1e-6;
}
BENCHMARK(R3_Render)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

const RegisterRatio ratio_r3({"R3", "render in loose bounds: marching every step / skipping empty space",
                              "R3_Render/0/real_time", "R3_Render/1/real_time", ">= 2", 2.0, false});

const RegisterRatio ratio_r1({"R1", "render of a 128^3 cache, 1 thread / hand-written march (time)", "R1_FeltRender",
                              "R1_HandWrittenMarch", "<= 1.0", 1.0, true});

}  // namespace
}  // namespace felt::bench
