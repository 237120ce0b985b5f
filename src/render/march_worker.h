// What each render thread keeps between the batches it runs: evaluators of the density
// and colour tapes (timed, for the statistics) and scratch arrays.
#pragma once

#include <chrono>
#include <vector>

#include <memory>

#include "field/evaluator.h"
#include "render/camera.h"
#include "render/density_eval.h"
#include "render/empty_space.h"

namespace felt {

// A tape's per-thread evaluator that times itself.
class TimedEval {
 public:
  explicit TimedEval(const Tape& t) : ev_(make_point_evaluator(t)) {}
  void eval(const float* x, const float* y, const float* z, size_t n, float* const* out) {
    if (n == 0) return;
    const auto start = std::chrono::steady_clock::now();
    ev_->eval(x, y, z, n, out);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    samples += n;
  }
  double seconds = 0;
  uint64_t samples = 0;

 private:
  std::unique_ptr<PointEvaluator> ev_;
};

// The density tape, and the emission and scattering colours compiled together.
struct Tapes {
  Tape density, colors;
};

// One ray of a tile's packet.
struct RayState {
  Ray ray;
  float t0 = 0, t1 = 0, T = 1;  // the march's extent; transmissivity so far
  Vec3 L;                       // light gathered so far
  int px = 0, py = 0;
  int k = 0;                        // the next step
  uint32_t span = 0, span_end = 0;  // its occupied spans in MarchWorker::spans
};

struct MarchWorker {
  DensityEval density;
  TimedEval colors;
  // The tile's rays and the ones still marching; the view march's points, the ray each
  // belongs to, their densities; the lit points, their positions, colours (emission
  // 0-2, scattering 3-5), summed colour and T_L.
  std::vector<RayState> rays;
  std::vector<uint32_t> live, owner, lit;
  std::vector<uint8_t> candidate, lcandidate;  // per point: its step lies in a special span
  std::vector<float> x, y, z, rho, c[6], px, py, pz, ct, tl;
  std::vector<float> segment;                // per point: the length of march its density stands for
  std::vector<float> lit_depth, lit_rho_ds;  // per lit point: kappa rho ds, and rho ds
  // The light march's own buffers: it runs between the view march's density
  // evaluation and its accumulation, so it must not touch the ones above.
  std::vector<float> tau, left, lx, ly, lz, lrho;
  std::vector<Vec3> ldir;
  std::vector<size_t> active;
  std::vector<int> lk, lstep;
  std::vector<uint32_t> lspan, lspan_end;
  // Occupied spans of each ray (view rays, light rays), for empty-space skipping.
  std::vector<EmptySpace::Span> spans, lspans;

  // `expected_points`: about how many density points the render evaluates (DensityEval).
  MarchWorker(const Tapes& t, const EmptySpace* zones, double expected_points = 0)
      : density(t.density, zones, expected_points), colors(t.colors) {}
};

}  // namespace felt
