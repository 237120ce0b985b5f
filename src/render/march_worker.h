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

// The density at march points: where a point lies in a special zone of `zones`, the
// zone's value (constant zones: the bit the tape would give) or its pruned tape (the
// same bits); elsewhere the full tape. Only points flagged as candidates (their step
// lies in a special span) are looked up, so rays and scenes without special zones pay
// nothing. Timed, for the statistics.
class DensityEval {
 public:
  DensityEval(const Tape& t, const EmptySpace* zones) : full_(&t), zones_(zones) {}

  void eval(const float* x, const float* y, const float* z, size_t n, float* const* out,
            const uint8_t* candidates = nullptr) {
    if (n == 0) return;
    const auto start = std::chrono::steady_clock::now();
    samples += n;
    tape_of_.assign(n, EmptySpace::kFullTape);
    bool any = false;
    if (zones_ && candidates)
      for (size_t i = 0; i < n; ++i)
        if (candidates[i]) {
          tape_of_[i] = zones_->special_at(Vec3(x[i], y[i], z[i]), &out[0][i]);
          any |= tape_of_[i] != EmptySpace::kFullTape;
        }
    if (!any) {
      evaluators_.of(*full_).eval(x, y, z, n, out);
    } else {
      evaluate_grouped(x, y, z, n, out[0]);
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  double seconds = 0;
  uint64_t samples = 0;           // points asked for
  uint64_t constant_samples = 0;  // of them, those a constant zone gave
  uint64_t pruned_samples = 0;    // and those a pruned tape evaluated

 private:
  // The points grouped by tape (a counting sort), each group evaluated by its tape.
  void evaluate_grouped(const float* x, const float* y, const float* z, size_t n, float* out) {
    const std::vector<const Tape*>& tapes = zones_->tapes();
    count_.resize(tapes.size(), 0);
    touched_.clear();
    for (size_t i = 0; i < n; ++i) {
      const uint32_t t = tape_of_[i];
      if (t == EmptySpace::kConstant) {
        ++constant_samples;
        continue;
      }
      if (count_[t]++ == 0) touched_.push_back(t);
    }
    size_t at = 0;
    for (const uint32_t t : touched_) {
      const size_t c = count_[t];
      count_[t] = uint32_t(at);  // now the group's first slot
      at += c;
    }
    gx_.resize(at), gy_.resize(at), gz_.resize(at), values_.resize(at), where_.resize(at);
    for (size_t i = 0; i < n; ++i) {
      const uint32_t t = tape_of_[i];
      if (t == EmptySpace::kConstant) continue;
      const size_t q = count_[t]++;
      gx_[q] = x[i], gy_[q] = y[i], gz_[q] = z[i], where_[q] = uint32_t(i);
    }
    size_t first = 0;
    for (const uint32_t t : touched_) {
      const size_t end = count_[t];
      float* v = values_.data() + first;
      evaluators_.of(*tapes[t]).eval(gx_.data() + first, gy_.data() + first, gz_.data() + first, end - first, &v);
      if (t != EmptySpace::kFullTape) pruned_samples += end - first;
      first = end;
      count_[t] = 0;
    }
    for (size_t q = 0; q < at; ++q) out[where_[q]] = values_[q];
  }

  const Tape* full_;
  const EmptySpace* zones_;
  PointEvaluators evaluators_;
  std::vector<uint32_t> tape_of_, count_, touched_, where_;
  std::vector<float> gx_, gy_, gz_, values_;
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
