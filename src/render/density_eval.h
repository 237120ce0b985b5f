// The renderer's density evaluation: constant zones and zones' pruned tapes
// (render/empty_space.h) where they apply, the full tape elsewhere.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "field/evaluator.h"
#include "field/tape.h"
#include "render/empty_space.h"

namespace felt {

// The density at march points: where a point lies in a special zone of `zones`, the
// zone's value (constant zones: the bit the tape would give) or its pruned tape (the
// same bits); elsewhere the full tape. Only points flagged as candidates (their step
// lies in a special span) are looked up, so rays and scenes without special zones pay
// nothing. Timed, for the statistics.
class DensityEval {
 public:
  DensityEval(const Tape& t, const EmptySpace* zones) : full_(&t), zones_(zones) {}

  // out[0] receives the density at the n points; `candidates` (optional) flags those to
  // look up in the zones.
  void eval(const float* x, const float* y, const float* z, size_t n, float* const* out,
            const uint8_t* candidates = nullptr);

  double seconds = 0;
  uint64_t samples = 0;           // points asked for
  uint64_t constant_samples = 0;  // of them, those a constant zone gave
  uint64_t pruned_samples = 0;    // and those a pruned tape evaluated

 private:
  // The points grouped by tape (a counting sort), each group evaluated by its tape.
  void evaluate_grouped(const float* x, const float* y, const float* z, size_t n, float* out);

  const Tape* full_;
  const EmptySpace* zones_;
  PointEvaluators evaluators_;
  std::vector<uint32_t> tape_of_, count_, touched_, where_;
  std::vector<float> gx_, gy_, gz_, values_;
};

}  // namespace felt
