// Which bricks of a domain a field must be evaluated in: the interval evaluator bounds
// the field over groups of bricks, coarse to fine, and a group whose bound pins every
// component to one value needs no evaluation (cachewrite's plan, dense or sparse).
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "field/prune.h"
#include "field/tape.h"
#include "math/domain.h"

namespace felt {

// What a grid keeps of the field written into it. A scalar grid may clamp its values to
// [lowest, highest] (a level set's band: beyond it only the side matters, as in
// OpenVDB's narrow bands); a brick the field's bounds put wholly beyond either end then
// holds that end, unevaluated.
struct ValueClamp {
  float lowest = -INFINITY, highest = INFINITY;
  bool clamps() const { return lowest > -INFINITY || highest < INFINITY; }
  float apply(float v) const { return v < lowest ? lowest : (v > highest ? highest : v); }  // NaN stays NaN
};

struct BrickPlan {
  static constexpr int64_t kSide = 8;  // cells along a brick's side (GridData::kBrick)
  int64_t bx = 0, by = 0, bz = 0;      // bricks along each axis
  int components = 1;
  std::vector<uint8_t> evaluate;  // per brick, x fastest: 1 where the field must be sampled
  std::vector<float> constant;    // components per brick: its value where not sampled
  // Per brick to sample, a tape pruned for its region (same bits as the program there),
  // owned by `pruned`; null where the program itself serves.
  std::vector<const Tape*> tape;
  std::shared_ptr<PrunedTapes> pruned;
  int64_t evaluated = 0;  // bricks to sample

  int64_t bricks() const { return bx * by * bz; }
};

// The bricks of `domain` where the (scalar or vector) program must be evaluated, on
// all cores; the same plan for any thread count. A bound only decides a brick when it is
// exact (lo == hi, no NaN) or, for a clamped scalar, wholly beyond one end.
BrickPlan plan_bricks(const Tape& program, const Domain& domain, int components, const ValueClamp& clamp);

}  // namespace felt
