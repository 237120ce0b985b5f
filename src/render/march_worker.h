// What each render thread keeps between the batches it runs: evaluators of the density
// and colour tapes (timed, for the statistics) and scratch arrays.
#pragma once

#include <chrono>
#include <vector>

#include <memory>

#include "field/evaluator.h"
#include "render/camera.h"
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

// The density at march points: the zone's value where a point lies in a constant zone
// (the bit the tape would give), else the timed tape. Only the points flagged as
// candidates (their step lies in a constant span) are looked up, so scenes and rays
// without constant zones pay nothing.
class DensityEval {
 public:
  DensityEval(const Tape& t, const EmptySpace* zones) : tape_(t), zones_(zones) {}
  void eval(const float* x, const float* y, const float* z, size_t n, float* const* out,
            const uint8_t* candidates = nullptr) {
    known_.clear();
    if (zones_ && candidates)
      for (size_t i = 0; i < n; ++i)
        if (candidates[i] && zones_->constant_at(Vec3(x[i], y[i], z[i]), &out[0][i])) known_.push_back(uint32_t(i));
    if (known_.empty()) return tape_.eval(x, y, z, n, out);
    constant_samples += known_.size();
    // The others, gathered, evaluated, scattered back.
    gx_.clear(), gy_.clear(), gz_.clear(), where_.clear();
    size_t next = 0;
    for (size_t i = 0; i < n; ++i) {
      if (next < known_.size() && known_[next] == i) {
        ++next;
        continue;
      }
      gx_.push_back(x[i]), gy_.push_back(y[i]), gz_.push_back(z[i]), where_.push_back(uint32_t(i));
    }
    values_.resize(where_.size());
    float* v = values_.data();
    tape_.eval(gx_.data(), gy_.data(), gz_.data(), where_.size(), &v);
    for (size_t q = 0; q < where_.size(); ++q) out[0][where_[q]] = values_[q];
  }
  const TimedEval& tape() const { return tape_; }
  uint64_t constant_samples = 0;  // points whose density a constant zone gave

 private:
  TimedEval tape_;
  const EmptySpace* zones_;
  std::vector<float> gx_, gy_, gz_, values_;
  std::vector<uint32_t> known_, where_;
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
  int k = 0;     // the next step
  int step = 0;  // the step being evaluated, its start and length
  float start = 0, len = 0;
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
  std::vector<uint8_t> candidate, lcandidate;  // per point: its step lies in a constant span
  std::vector<float> x, y, z, rho, c[6], px, py, pz, ct, tl;
  // The light march's own buffers: it runs between the view march's density
  // evaluation and its accumulation, so it must not touch the ones above.
  std::vector<float> tau, left, lx, ly, lz, lrho;
  std::vector<Vec3> ldir;
  std::vector<size_t> active;
  std::vector<int> lk;
  std::vector<uint32_t> lspan, lspan_end;
  // Occupied spans of each ray (view rays, light rays), for empty-space skipping.
  std::vector<EmptySpace::Span> spans, lspans;

  MarchWorker(const Tapes& t, const EmptySpace* zones) : density(t.density, zones), colors(t.colors) {}
};

}  // namespace felt
