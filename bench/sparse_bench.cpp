// V1-V3: reads of a sparse cache (a narrow-band sphere level set on 512^3 cells): random
// trilinear samples in the band against OpenVDB's BoxSampler over the same tree of
// leaves and OpenVDB tiles, and samples along rays (a render's access pattern) against the same
// values stored densely.
#include <benchmark/benchmark.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "field/eval_batch.h"
#include "grid/cache.h"
#include "math/hash_rng.h"
#include "ratio.h"

namespace felt::bench {
namespace {

constexpr size_t kSparseSamples = 1000000;
constexpr int kN = 512;
constexpr float kBand = 0.02f;

struct SparseSetup {
  Domain domain{{0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {1.0f / kN, 1.0f / kN, 1.0f / kN}};
  GridRef sparse, dense;
  openvdb::FloatGrid::Ptr vdb;
  std::vector<float> x, y, z;     // random points in the band
  std::vector<float> rx, ry, rz;  // points along rays through the sphere, in ray order
  SparseSetup() {
    openvdb::initialize();
    const Field sphere = Field(0.35f) - length(identity() - Field(Vec3(0.5f, 0.5f, 0.5f)));
    GridOptions options;
    options.clamp = {-kBand, kBand};
    options.storage = Storage::Sparse;
    sparse = sample_to_grid(sphere, domain, -kBand, Outside::Background, options);
    options.storage = Storage::Dense;
    dense = sample_to_grid(sphere, domain, -kBand, Outside::Background, options);
    // The same tree in OpenVDB: a leaf per stored brick, a tile per constant brick that
    // is not the background.
    vdb = openvdb::FloatGrid::create(-kBand);
    const double h = 1.0 / kN;
    openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
    m.preScale(openvdb::Vec3d(h));
    m.postTranslate(openvdb::Vec3d(0.5 * h));
    vdb->setTransform(openvdb::math::Transform::createLinearTransform(m));
    const SparseBricks& s = sparse->sparse_bricks();
    auto acc = vdb->getAccessor();
    for (int64_t bk = 0; bk < s.bz; ++bk)
      for (int64_t bj = 0; bj < s.by; ++bj)
        for (int64_t bi = 0; bi < s.bx; ++bi) {
          const uint32_t block = s.table[size_t((bk * s.by + bj) * s.bx + bi)];
          const openvdb::Coord o(int(bi * 8), int(bj * 8), int(bk * 8));
          if (block < s.constant_blocks) {
            const float v = sparse->at(o.x(), o.y(), o.z());
            if (v != -kBand) vdb->tree().addTile(1, o, v, false);
            continue;
          }
          for (int k = 0; k < 8; ++k)
            for (int j = 0; j < 8; ++j)
              for (int i = 0; i < 8; ++i)
                acc.setValue(o.offsetBy(i, j, k), sparse->at(o.x() + i, o.y() + j, o.z() + k));
        }
    // Random points where the values are stored: near the sphere's surface.
    for (uint32_t i = 0; x.size() < kSparseSamples; ++i) {
      const Vec3 p(unit_float(hash32(9, i, 0)), unit_float(hash32(9, i, 1)), unit_float(hash32(9, i, 2)));
      if (std::fabs(length(p - Vec3(0.5f, 0.5f, 0.5f)) - 0.35f) > kBand) continue;
      x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
    }
    // Rays from random points on a face across the cube, stepped by half a cell.
    for (uint32_t r = 0; rx.size() < kSparseSamples; ++r) {
      const Vec3 a(unit_float(hash32(11, r, 0)), unit_float(hash32(11, r, 1)), 0.0f);
      const Vec3 b(unit_float(hash32(11, r, 2)), unit_float(hash32(11, r, 3)), 1.0f);
      for (int t = 0; t < 2 * kN && rx.size() < kSparseSamples; ++t) {
        const Vec3 p = a + (b - a) * (float(t) / float(2 * kN));
        rx.push_back(p.x), ry.push_back(p.y), rz.push_back(p.z);
      }
    }
  }
};
const SparseSetup& setup() {
  static const SparseSetup s;
  return s;
}

using VdbSampler = openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler>;

// The program reading `grid`, checked against OpenVDB on a spread of the points first.
void felt_reads(benchmark::State& state, const GridRef& grid, const std::vector<float>& x, const std::vector<float>& y,
                const std::vector<float>& z) {
  const SparseSetup& s = setup();
  const Tape prog = compile({grid_field(grid)});
  BatchEvaluator ev(prog);
  std::vector<float> out(kSparseSamples);
  float* o = out.data();
  ev.eval(x.data(), y.data(), z.data(), kSparseSamples, &o);
  openvdb::FloatGrid::ConstAccessor acc = s.vdb->getConstAccessor();
  VdbSampler sampler(acc, s.vdb->transform());
  for (size_t i = 0; i < kSparseSamples; i += 97) {
    // Inside the hull of the cell centres both interpolate alike.
    const float lo = 0.5f / kN, hi = 1 - 0.5f / kN;
    if (!(x[i] >= lo && x[i] <= hi && y[i] >= lo && y[i] <= hi && z[i] >= lo && z[i] <= hi)) continue;
    const float v = float(sampler.wsSample(openvdb::Vec3d(x[i], y[i], z[i])));
    if (std::fabs(v - out[i]) > 1e-6f) {
      std::fprintf(stderr, "benchmark self-check failed: sparse sample %zu: FELT %g, OpenVDB %g\n", i, double(out[i]),
                   double(v));
      std::exit(1);
    }
  }
  for (auto _ : state) {
    ev.eval(x.data(), y.data(), z.data(), kSparseSamples, &o);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kSparseSamples));
}

// OpenVDB's BoxSampler through one accessor, as a renderer would use it, at the points.
void vdb_reads(benchmark::State& state, const std::vector<float>& x, const std::vector<float>& y,
               const std::vector<float>& z) {
  const SparseSetup& s = setup();
  std::vector<float> out(kSparseSamples);
  for (auto _ : state) {
    openvdb::FloatGrid::ConstAccessor acc = s.vdb->getConstAccessor();
    VdbSampler sampler(acc, s.vdb->transform());
    for (size_t i = 0; i < kSparseSamples; ++i) out[i] = float(sampler.wsSample(openvdb::Vec3d(x[i], y[i], z[i])));
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kSparseSamples));
}

void V1_OpenVdbBoxSamplerSparse(benchmark::State& state) { vdb_reads(state, setup().x, setup().y, setup().z); }
void V1_FeltSparseRead(benchmark::State& state) { felt_reads(state, setup().sparse, setup().x, setup().y, setup().z); }

void V2_FeltDenseRays(benchmark::State& state) { felt_reads(state, setup().dense, setup().rx, setup().ry, setup().rz); }
void V2_FeltSparseRays(benchmark::State& state) {
  felt_reads(state, setup().sparse, setup().rx, setup().ry, setup().rz);
}

void V3_OpenVdbBoxSamplerRays(benchmark::State& state) { vdb_reads(state, setup().rx, setup().ry, setup().rz); }

BENCHMARK(V1_OpenVdbBoxSamplerSparse)->Unit(benchmark::kMillisecond);
BENCHMARK(V1_FeltSparseRead)->Unit(benchmark::kMillisecond);
BENCHMARK(V2_FeltDenseRays)->Unit(benchmark::kMillisecond);
BENCHMARK(V2_FeltSparseRays)->Unit(benchmark::kMillisecond);
BENCHMARK(V3_OpenVdbBoxSamplerRays)->Unit(benchmark::kMillisecond);

const RegisterRatio ratio_v1(
    {"V1", "random trilinear samples in a sparse narrow band: OpenVDB BoxSampler / FELT sparse (speed-up)",
     "V1_OpenVdbBoxSamplerSparse", "V1_FeltSparseRead", ">= 2", 2.0, false});
const RegisterRatio ratio_v2({"V2", "samples along rays: FELT sparse / FELT dense (time)", "V2_FeltSparseRays",
                              "V2_FeltDenseRays", "<= 1.5", 1.5, true});
const RegisterRatio ratio_v3({"V3", "samples along rays: OpenVDB BoxSampler / FELT sparse (speed-up)",
                              "V3_OpenVdbBoxSamplerRays", "V2_FeltSparseRays", ">= 2", 2.0, false});

}  // namespace
}  // namespace felt::bench
