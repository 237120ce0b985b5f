// The renderer's density evaluation: constant zones and zones' pruned tapes
// (render/empty_space.h) where they apply, the full tape elsewhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "field/evaluator.h"
#include "field/tape.h"
#include "render/empty_space.h"

namespace felt {

// The density at march points: where a point lies in a special zone of `zones`, the
// zone's value (constant zones: the bit the tape would give) or its pruned tape (the
// same bits); elsewhere the full tape. Only points flagged as candidates (their step
// lies in a special span) are looked up, so rays and scenes without special zones pay
// nothing. Timed, for the statistics. `expected_points` (all threads' together) lets the
// full tape have the compiled backend where that pays (field/evaluator.h).
class DensityEval {
 public:
  DensityEval(const Tape& t, const EmptySpace* zones, double expected_points = 0)
      : full_(&t), zones_(zones), expected_points_(expected_points) {}

  // out[0] receives the density at the n points; `candidates` (optional) flags those to
  // look up in the zones.
  void eval(const float* x, const float* y, const float* z, size_t n, float* const* out,
            const uint8_t* candidates = nullptr);

  // Whether the full tape's evaluator is the compiled backend's.
  bool compiled() const { return full_tape_ && full_tape_->relative_cost() < 1; }

  double seconds = 0;
  uint64_t samples = 0;           // points asked for
  uint64_t constant_samples = 0;  // of them, those a constant zone gave
  uint64_t pruned_samples = 0;    // and those a pruned tape evaluated

 private:
  // The points grouped by tape (a counting sort), each group evaluated by its tape.
  void evaluate_grouped(const float* x, const float* y, const float* z, size_t n, float* out);

  PointEvaluator& full_tape();

  const Tape* full_;
  const EmptySpace* zones_;
  double expected_points_;
  std::unique_ptr<PointEvaluator> full_tape_;                     // made when first asked for
  double full_cost_ = 0;                                          // its length times its relative cost
  std::vector<std::unique_ptr<PointEvaluator>> zone_evaluators_;  // by zone tape index (not hashed), made when needed
  std::vector<uint32_t> group_;                                   // per zone tape, the group its points join this batch
  std::vector<uint32_t> tape_of_, count_, touched_, where_;
  std::vector<float> gx_, gy_, gz_, values_;
};

}  // namespace felt
