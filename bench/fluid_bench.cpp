// P4: fftdivfree against bare FFTW of the same size; P8: one buoyant smoke step at
// 64x96x64 with closed walls, as the notes' script builds it, against Mantaflow's
// measured plume step on this kind of machine.
#include <benchmark/benchmark.h>
#include <fftw3.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fluid/fftdivfree.h"
#include "grid/cache.h"
#include "noise/noise_fields.h"
#include "ratio.h"
#include "util/fftw_planner.h"
#include "util/parallel.h"

namespace felt::bench {
namespace {

// ---- P4 -------------------------------------------------------------------------------

constexpr int kP4 = 128;

const Domain& p4_domain() {
  static const Domain d = Domain::with_cells(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3(0, 0, 0), {kP4, kP4, kP4});
  return d;
}

// A cached velocity on the projection's own cells: what fftdivfree samples is then
// the grid itself (trilinear at cell centres), so the measure is the projection.
const Field& p4_velocity() {
  static const Field u = grid_field(sample_to_grid(
      noisy_velocity(perlin(7), Vec3(0.37f, 1.73f, 2.11f), Vec3(4.19f, 3.07f, 5.71f)) * Field(1.0f), p4_domain()));
  return u;
}

void P4_BareFftw(benchmark::State& state) {
  // Three r2c and three c2r transforms of 128^3, FFTW's own threads, the same flags.
  const int n = kP4;
  const size_t real = size_t(n) * n * n, spec = size_t(n) * n * (n / 2 + 1);
  float* in[3];
  fftwf_complex* out[3];
  for (int c = 0; c < 3; ++c) {
    in[c] = fftwf_alloc_real(real);
    out[c] = fftwf_alloc_complex(spec);
  }
  fftwf_plan forward[3], inverse[3];
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftwf_init_threads();
    fftwf_plan_with_nthreads(thread_count());
    for (int c = 0; c < 3; ++c) {
      forward[c] = fftwf_plan_dft_r2c_3d(n, n, n, in[c], out[c], FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
      inverse[c] = fftwf_plan_dft_c2r_3d(n, n, n, out[c], in[c], FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
    }
    fftwf_plan_with_nthreads(1);
  }
  for (int c = 0; c < 3; ++c)
    for (size_t i = 0; i < real; ++i) in[c][i] = float((i * 2654435761u + unsigned(c)) % 1000) * 1e-3f;
  for (auto _ : state) {
    for (int c = 0; c < 3; ++c) fftwf_execute(forward[c]);
    for (int c = 0; c < 3; ++c) fftwf_execute(inverse[c]);
    benchmark::DoNotOptimize(in[0]);
  }
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  for (int c = 0; c < 3; ++c) {
    fftwf_destroy_plan(forward[c]);
    fftwf_destroy_plan(inverse[c]);
    fftwf_free(in[c]);
    fftwf_free(out[c]);
  }
}

void P4_FeltFftDivFree(benchmark::State& state) {
  const Field& u = p4_velocity();
  GridRef p = fft_divergence_free(u, p4_domain(), FlowBoundary::Periodic);  // plans made here, once
  // Self-check: projecting again changes nothing (P P = P).
  const GridRef twice = fft_divergence_free(grid_field(p), p4_domain(), FlowBoundary::Periodic);
  double worst = 0, largest = 0;
  for (size_t i = 0; i < p->value_count(); ++i) {
    worst = std::max(worst, double(std::fabs(p->data()[i] - twice->data()[i])));
    largest = std::max(largest, double(std::fabs(p->data()[i])));
  }
  if (!(worst <= 1e-5 * largest)) {
    std::fprintf(stderr, "benchmark self-check failed: P4 projection not idempotent (%g of %g)\n", worst, largest);
    std::exit(1);
  }
  for (auto _ : state) {
    p = fft_divergence_free(u, p4_domain(), FlowBoundary::Periodic);
    benchmark::DoNotOptimize(p->data());
  }
}

BENCHMARK(P4_BareFftw)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(P4_FeltFftDivFree)->Unit(benchmark::kMillisecond)->UseRealTime();

const RegisterRatio ratio_p4({"P4", "fftdivfree 128^3 / bare FFTW 3 r2c + 3 c2r (time)", "P4_FeltFftDivFree/real_time",
                              "P4_BareFftw/real_time", "<= 1.2", 1.2, true});

// ---- P8 -------------------------------------------------------------------------------

// The state of a plume after a few steps, at 64x96x64 cells of 1/64 with closed walls.
struct Plume {
  Domain region = Domain::with_cells(Vec3(0, 0, 0), Vec3(1, 1.5f, 1), Vec3(0, 0, 0), {64, 96, 64});
  float dt = 0.02f;
  Field gravity = Field(Vec3(0, -9.8f, 0));
  Field source;
  Field density, velocity;
  Plume() {
    const Field d = identity() - Field(Vec3(0.5f, 0.15f, 0.5f));
    source = mask(Field(0.01f) - dot(d, d)) * Field(dt);  // a sphere of radius 0.1
    density = Field(0.0f);
    velocity = Field(Vec3(0, 0, 0));
    for (int i = 0; i < 8; ++i) step();
  }
  // The notes' loop (6.4, 6.5, projection), density cached, walls closed.
  Field advect_density() const {
    return grid_field(sample_to_grid(advect(density, velocity, Field(dt)) + source, region));
  }
  Field project(const Field& rho) const {
    return grid_field(fft_divergence_free(advect(velocity, velocity, Field(dt)) - Field(dt) * gravity * rho, region,
                                          FlowBoundary::Closed));
  }
  void step() {
    density = advect_density();
    velocity = project(density);
  }
};
Plume& plume() {
  static Plume p;
  return p;
}

void P8_FeltStep(benchmark::State& state) {
  const Plume& p = plume();
  for (auto _ : state) {
    const Field rho = p.advect_density();
    benchmark::DoNotOptimize(p.project(rho).node());
  }
}
void P8_FeltDensityAdvection(benchmark::State& state) {
  const Plume& p = plume();
  for (auto _ : state) benchmark::DoNotOptimize(p.advect_density().node());
}
void P8_FeltVelocityStep(benchmark::State& state) {
  // Advecting the velocity and adding buoyancy are sampled inside fftdivfree.
  const Plume& p = plume();
  for (auto _ : state) benchmark::DoNotOptimize(p.project(p.density).node());
}
void P8_FeltProjectionOnly(benchmark::State& state) {
  // The projection of an already cached velocity: the FFT share of the velocity step.
  const Plume& p = plume();
  for (auto _ : state)
    benchmark::DoNotOptimize(fft_divergence_free(p.velocity, p.region, FlowBoundary::Closed)->data());
}

BENCHMARK(P8_FeltStep)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(P8_FeltDensityAdvection)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(P8_FeltVelocityStep)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(P8_FeltProjectionOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

// Mantaflow's plume at 64x96x64 (semi-Lagrangian advection, multigrid pressure):
// 0.271 s per step, measured on this kind of 2-core machine (issue 11).
const RegisterRatio ratio_p8({"P8", "Mantaflow plume step 0.271 s / FELT buoyant step (speed-up)", "=0.271",
                              "P8_FeltStep/real_time", ">= 3", 3.0, false});

}  // namespace
}  // namespace felt::bench
