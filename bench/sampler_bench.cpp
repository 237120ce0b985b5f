// B2: trilinear sampling of a 128^3 cache through the FELT engine against OpenVDB's
// BoxSampler with a ValueAccessor over a FloatGrid holding the same values.
#include <benchmark/benchmark.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "field/eval_batch.h"
#include "grid/cache.h"
#include "math/hash_rng.h"
#include "noise/noise_fields.h"
#include "ratio.h"

namespace felt::bench {
namespace {

constexpr size_t kRandomSamples = 1000000;

struct Setup {
  Domain domain{{0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {1.0f / 128, 1.0f / 128, 1.0f / 128}};
  GridRef grid;
  openvdb::FloatGrid::Ptr vdb;
  std::vector<float> x, y, z;
  Setup() {
    openvdb::initialize();
    grid = sample_to_grid(fractal_sum(perlin(), 3, 4, 2, 0.5f), domain);
    vdb = openvdb::FloatGrid::create(0.0f);
    const double h = 1.0 / 128;
    // Voxel (i,j,k) centred at ((i + 0.5) h, ...), as FELT's cell centres.
    openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
    m.preScale(openvdb::Vec3d(h));
    m.postTranslate(openvdb::Vec3d(0.5 * h));
    vdb->setTransform(openvdb::math::Transform::createLinearTransform(m));
    auto acc = vdb->getAccessor();
    for (int k = 0; k < 128; ++k)
      for (int j = 0; j < 128; ++j)
        for (int i = 0; i < 128; ++i) acc.setValue(openvdb::Coord(i, j, k), grid->at(i, j, k));
    // Random points inside the hull of cell centres, where both interpolate the same way.
    const float lo = 0.5f / 128, span = 127.0f / 128;
    for (uint32_t i = 0; i < kRandomSamples; ++i) {
      x.push_back(lo + span * unit_float(hash32(5, i, 0)));
      y.push_back(lo + span * unit_float(hash32(5, i, 1)));
      z.push_back(lo + span * unit_float(hash32(5, i, 2)));
    }
  }
};
const Setup& setup() {
  static const Setup s;
  return s;
}

float vdb_sample(const openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler>& s,
                 float x, float y, float z) {
  return s.wsSample(openvdb::Vec3d(x, y, z));
}

void B2_OpenVdbBoxSampler(benchmark::State& state) {
  const Setup& s = setup();
  std::vector<float> out(kRandomSamples);
  for (auto _ : state) {
    openvdb::FloatGrid::ConstAccessor acc = s.vdb->getConstAccessor();
    openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampler(
        acc, s.vdb->transform());
    for (size_t i = 0; i < kRandomSamples; ++i) out[i] = vdb_sample(sampler, s.x[i], s.y[i], s.z[i]);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kRandomSamples));
}

void B2_FeltCacheRead(benchmark::State& state) {
  const Setup& s = setup();
  const Tape prog = compile({grid_field(s.grid)});
  BatchEvaluator ev(prog);
  std::vector<float> out(kRandomSamples);
  float* o = out.data();
  ev.eval(s.x.data(), s.y.data(), s.z.data(), kRandomSamples, &o);
  {
    openvdb::FloatGrid::ConstAccessor acc = s.vdb->getConstAccessor();
    openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampler(
        acc, s.vdb->transform());
    for (size_t i = 0; i < kRandomSamples; i += 97) {
      const float v = vdb_sample(sampler, s.x[i], s.y[i], s.z[i]);
      if (std::fabs(v - out[i]) > 1e-5f) {
        std::fprintf(stderr, "benchmark self-check failed: B2 sample %zu: FELT %g, OpenVDB %g\n", i, double(out[i]),
                     double(v));
        std::exit(1);
      }
    }
  }
  for (auto _ : state) {
    ev.eval(s.x.data(), s.y.data(), s.z.data(), kRandomSamples, &o);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kRandomSamples));
}

BENCHMARK(B2_OpenVdbBoxSampler)->Unit(benchmark::kMillisecond);
BENCHMARK(B2_FeltCacheRead)->Unit(benchmark::kMillisecond);

const RegisterRatio ratio_b2({"B2", "random trilinear samples: OpenVDB BoxSampler / FELT (speed-up)",
                              "B2_OpenVdbBoxSampler", "B2_FeltCacheRead", ">= 2", 2.0, false});

}  // namespace
}  // namespace felt::bench
