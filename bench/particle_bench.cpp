// P1: gridless particle-field queries (10^5 particles, ~30 kernels over each point)
// through FELT's cell index and batch evaluator, against brute force over every particle,
// the same points per iteration; single-threaded, so items per second are per core.
// W1: wisp children generated and splatted, FELT's rasterize_wisps on one thread
// against a hand-written loop doing the same noise and the same trilinear splat into a
// float grid; items are children, so the rate is children per second per core.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "field/eval_batch.h"
#include "math/hash_rng.h"
#include "noise/noise_source.h"
#include "noise/perlin.h"
#include "particles/particle_field.h"
#include "particles/wisps.h"
#include "ratio.h"
#include "util/parallel.h"

namespace felt::bench {
namespace {

// ---- P1 -------------------------------------------------------------------------------

constexpr size_t kParticles = 100000, kQueries = 4096;

struct Cloud {
  ParticleSet p;
  float radius;
  std::vector<float> x, y, z;
  Cloud() {
    // n (4/3) pi r^3 = 30: each point lies inside about 30 kernels.
    radius = float(std::cbrt(30.0 / (double(kParticles) * 4.0 / 3.0 * M_PI)));
    for (uint32_t i = 0; i < kParticles; ++i)
      p.positions.emplace_back(unit_float(hash32(21, i, 0)), unit_float(hash32(21, i, 1)),
                               unit_float(hash32(21, i, 2)));
    std::vector<float> d(kParticles);
    for (uint32_t i = 0; i < kParticles; ++i) d[i] = 0.5f + unit_float(hash32(21, i, 3));
    p.set_scalar("density", d);
    for (uint32_t i = 0; i < kQueries; ++i) {
      x.push_back(0.05f + 0.9f * unit_float(hash32(22, i, 0)));
      y.push_back(0.05f + 0.9f * unit_float(hash32(22, i, 1)));
      z.push_back(0.05f + 0.9f * unit_float(hash32(22, i, 2)));
    }
  }
  float brute(float qx, float qy, float qz) const {
    const float ih = 1 / (radius * radius);
    const std::vector<float>& d = p.scalars.at("density");
    float s = 0;
    for (size_t i = 0; i < kParticles; ++i) {
      const float dx = qx - p.positions[i].x, dy = qy - p.positions[i].y, dz = qz - p.positions[i].z;
      const float t = 1 - (dx * dx + dy * dy + dz * dz) * ih;
      if (t > 0) s += d[i] * t * t * t;
    }
    return s;
  }
};
const Cloud& cloud() {
  static const Cloud c;
  return c;
}

void P1_BruteForce(benchmark::State& state) {
  const Cloud& c = cloud();
  std::vector<float> out(kQueries);
  for (auto _ : state) {
    for (size_t i = 0; i < kQueries; ++i) out[i] = c.brute(c.x[i], c.y[i], c.z[i]);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kQueries));
}

void P1_FeltParticleField(benchmark::State& state) {
  const Cloud& c = cloud();
  const Tape prog = compile({particle_field(c.p, "density", c.radius)});
  BatchEvaluator ev(prog);
  std::vector<float> out(kQueries);
  float* o = out.data();
  ev.eval(c.x.data(), c.y.data(), c.z.data(), kQueries, &o);
  double kernels = 0;
  for (size_t i = 0; i < kQueries; ++i) {
    const float want = c.brute(c.x[i], c.y[i], c.z[i]);
    if (!(std::fabs(out[i] - want) <= 1e-4f * (1 + want))) {
      std::fprintf(stderr, "benchmark self-check failed: P1 differs at %zu (%g, %g)\n", i, out[i], want);
      std::exit(1);
    }
    kernels += want;
  }
  // 30 kernels over a point average 30 * 0.152 (the kernel's mean over its ball) = 4.6.
  if (!(kernels / kQueries > 3)) {
    std::fprintf(stderr, "benchmark self-check failed: P1 mean field %g\n", kernels / kQueries);
    std::exit(1);
  }
  for (auto _ : state) {
    ev.eval(c.x.data(), c.y.data(), c.z.data(), kQueries, &o);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kQueries));
}

// The same field sampled in the order a consumer visits points: the cell centres of a
// 16^3 cells of a 96^3 raster of the cube (rasterize, cachewrite), 4096 per iteration.
void P1_FeltParticleFieldCoherent(benchmark::State& state) {
  const Cloud& c = cloud();
  const Tape prog = compile({particle_field(c.p, "density", c.radius)});
  BatchEvaluator ev(prog);
  std::vector<float> x, y, z, out(kQueries);
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i)
        x.push_back((40.5f + float(i)) / 96), y.push_back((40.5f + float(j)) / 96),
            z.push_back((40.5f + float(k)) / 96);
  float* o = out.data();
  for (auto _ : state) {
    ev.eval(x.data(), y.data(), z.data(), kQueries, &o);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kQueries));
}

BENCHMARK(P1_BruteForce)->Unit(benchmark::kMillisecond);
BENCHMARK(P1_FeltParticleField)->Unit(benchmark::kMillisecond);
BENCHMARK(P1_FeltParticleFieldCoherent)->Unit(benchmark::kMillisecond);

const RegisterRatio ratio_p1({"P1", "particle field, 10^5 particles: brute force / FELT's index (speed-up)",
                              "P1_BruteForce", "P1_FeltParticleField", ">= 100", 100.0, false});

// ---- W1 -------------------------------------------------------------------------------

constexpr int64_t kChildren = 1 << 20;
constexpr int kGridCells = 128;

WispParams cover_params() {
  WispParams w;
  w.children = kChildren;
  w.octaves = 5, w.rough = 0.5f, w.levy = 0.5f, w.levyalpha = 2, w.freq = 1.2f, w.amplitude = 0.8f, w.clump = 0.3f;
  w.corr = 0.999f, w.seed = 1;
  return w;
}

ParticleSet guide() {
  ParticleSet g;
  g.positions = {Vec3(0)};
  g.set_scalar("radius", {1.0f});
  return g;
}

const Domain& box() {
  static const Domain d = Domain::with_cells(Vec3(-3), Vec3(6), Vec3(0), {kGridCells, kGridCells, kGridCells});
  return d;
}

float fs(const std::array<uint8_t, 512>& perm, const WispParams& p, float x, float y, float z) {
  float sum = 0, f = p.freq, amp = 1;
  for (int k = 0; k < int(p.octaves); ++k, f *= p.fjump, amp *= p.rough)
    sum += amp * perlin_noise(perm, x * f, y * f, z * f);
  return sum;
}

// The same children as WispGenerator (the same counter-based numbers, walk, noise and
// offsets), written as one loop, splatted with float +=.
void wisps_by_hand(const WispParams& p, std::vector<float>& grid) {
  const auto& perm = NoiseSource::get(NoiseKind::Perlin, p.seed)->permutation();
  const uint32_t key = hash32(p.seed, 0u);
  auto offset = [&](uint32_t use) {
    const uint32_t h = hash32(p.seed, 0u, 0x51f15e00U + use);
    return Vec3(unit_float(hash32(h, 1)), unit_float(hash32(h, 2)), unit_float(hash32(h, 3))) * 16.0f;
  };
  const Vec3 o1 = offset(1), oa = offset(2), ob = offset(3), oc = offset(4);
  const Domain::Affine t = box().world_to_index();
  Vec3 d;
  for (int64_t i = 0; i < p.children; ++i) {
    const uint32_t h = hash32(key, uint32_t(i), 0u);
    const float u1 = unit_float(hash32(h, 1)), u2 = unit_float(hash32(h, 2));
    if (i % kWalkLength == 0) {
      const float z = 1 - 2 * u1, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 6.2831853f * u2;
      d = Vec3(r * std::cos(phi), r * std::sin(phi), z);
    } else {
      const float c = 1 - 2 * (1 - p.corr) * u1, phi = 6.2831853f * u2;
      const float sign = std::copysign(1.0f, d.z), a = -1 / (sign + d.z), b = d.x * d.y * a;
      const Vec3 t1(1 + sign * d.x * d.x * a, sign * b, -sign * d.x), t2(b, sign + d.y * d.y * a, -d.y);
      d = normalize(d * c + (t1 * std::cos(phi) + t2 * std::sin(phi)) * std::sqrt(std::max(0.0f, 1 - c * c)));
    }
    float r = std::pow(std::fabs(1 + fs(perm, p, d.x + o1.x, d.y + o1.y, d.z + o1.z)), p.clump);
    r += p.levy * (std::pow(1 - unit_float(hash32(h, 3)), -1 / p.levyalpha) - 1);
    Vec3 x = d * r;
    x = x + Vec3(fs(perm, p, x.x + oa.x, x.y + oa.y, x.z + oa.z), fs(perm, p, x.x + ob.x, x.y + ob.y, x.z + ob.z),
                 fs(perm, p, x.x + oc.x, x.y + oc.y, x.z + oc.z)) *
                p.amplitude;
    const Vec3 u = t.a * x + t.b;
    const float flx = std::floor(u.x), fly = std::floor(u.y), flz = std::floor(u.z);
    if (!(flx >= -1 && fly >= -1 && flz >= -1 && flx < kGridCells && fly < kGridCells && flz < kGridCells)) continue;
    const int ix = int(flx), iy = int(fly), iz = int(flz);
    const float fx = u.x - flx, fy = u.y - fly, fz = u.z - flz;
    for (int corner = 0; corner < 8; ++corner) {
      const int ci = ix + (corner & 1), cj = iy + ((corner >> 1) & 1), ck = iz + (corner >> 2);
      if (ci < 0 || cj < 0 || ck < 0 || ci >= kGridCells || cj >= kGridCells || ck >= kGridCells) continue;
      grid[size_t((ck * kGridCells + cj) * kGridCells + ci)] +=
          ((corner & 1) ? fx : 1 - fx) * ((corner & 2) ? fy : 1 - fy) * ((corner & 4) ? fz : 1 - fz);
    }
  }
}

void W1_HandWrittenWisps(benchmark::State& state) {
  std::vector<float> grid(size_t(kGridCells) * kGridCells * kGridCells);
  for (auto _ : state) {
    std::fill(grid.begin(), grid.end(), 0.0f);
    wisps_by_hand(cover_params(), grid);
    benchmark::DoNotOptimize(grid.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kChildren);
}

void W1_FeltWisps(benchmark::State& state) {
  const WispGenerator gen(guide(), cover_params(), 0);
  // The same children: the hand-written grid, in child units, is FELT's (mass per cell
  // volume) up to float rounding.
  std::vector<float> by_hand(size_t(kGridCells) * kGridCells * kGridCells, 0.0f);
  wisps_by_hand(cover_params(), by_hand);
  const GridRef g = rasterize_wisps(gen, box());
  const Vec3 h = box().cell_size();
  const double per_child = gen.child_mass(0) / (double(h.x) * h.y * h.z);
  double worst = 0, total = 0;
  for (size_t i = 0; i < by_hand.size(); ++i) {
    worst = std::max(worst, std::fabs(double(g->data()[i]) / per_child - by_hand[i]));
    total += by_hand[i];
  }
  if (!(worst < 1e-3) || !(total > 0.9 * kChildren)) {
    std::fprintf(stderr, "benchmark self-check failed: W1 grids differ by %g children (%g splatted)\n", worst, total);
    std::exit(1);
  }
  set_thread_count(1);
  for (auto _ : state) benchmark::DoNotOptimize(rasterize_wisps(gen, box()));
  set_thread_count(0);
  state.SetItemsProcessed(int64_t(state.iterations()) * kChildren);
}

BENCHMARK(W1_HandWrittenWisps)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(W1_FeltWisps)->Unit(benchmark::kMillisecond)->UseRealTime();

const RegisterRatio ratio_w1({"W1", "wisps, 2^20 children, one thread: FELT / hand-written loop (time)",
                              "W1_FeltWisps/real_time", "W1_HandWrittenWisps/real_time", "<= 1.3", 1.3, true});

}  // namespace
}  // namespace felt::bench
