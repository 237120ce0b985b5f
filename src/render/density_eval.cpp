// Constant zones, zones' tapes, the full tape: the density at march points.
#include "render/density_eval.h"

#include <chrono>

namespace felt {

PointEvaluator& DensityEval::full_tape() {
  if (!full_tape_) {
    full_tape_ = make_point_evaluator(*full_, expected_points_);
    full_cost_ = full_tape_->relative_cost() * double(full_->code.size());
  }
  return *full_tape_;
}

void DensityEval::eval(const float* x, const float* y, const float* z, size_t n, float* const* out,
                       const uint8_t* candidates) {
  if (n == 0) return;
  const auto start = std::chrono::steady_clock::now();
  samples += n;
  bool any = false;
  if (zones_ && candidates) {
    tape_of_.assign(n, EmptySpace::kFullTape);
    for (size_t i = 0; i < n; ++i)
      if (candidates[i]) {
        tape_of_[i] = zones_->special_at(Vec3(x[i], y[i], z[i]), &out[0][i]);
        any |= tape_of_[i] != EmptySpace::kFullTape;
      }
  }
  if (!any) {
    full_tape().eval(x, y, z, n, out);
  } else {
    evaluate_grouped(x, y, z, n, out[0]);
  }
  seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A group of c points on a zone's tape of n instructions costs the interpreter about
// n (kDispatch + c) lane-operations, the same points on the full tape c times its length
// and relative cost (its batch is full): a group that would cost more on its own joins
// the full tape's. The same bits either way. kDispatch, an instruction's dispatch in
// lanes of arithmetic, is an estimate, not a study; with it the CSG render (bench X2a)
// went from 123 to 98 ms with its full tape compiled, and no slower interpreted.
constexpr double kDispatch = 32;

void DensityEval::evaluate_grouped(const float* x, const float* y, const float* z, size_t n, float* out) {
  const std::vector<const Tape*>& tapes = zones_->tapes();
  PointEvaluator& full = full_tape();
  count_.resize(tapes.size(), 0);
  group_.resize(tapes.size());
  if (zone_evaluators_.size() < tapes.size()) zone_evaluators_.resize(tapes.size());
  touched_.clear();
  for (size_t i = 0; i < n; ++i) {
    const uint32_t t = tape_of_[i];
    if (t == EmptySpace::kConstant) {
      ++constant_samples;
      continue;
    }
    if (count_[t]++ == 0) touched_.push_back(t);
  }
  // Which group each tape's points join, and where each group starts.
  if (count_[EmptySpace::kFullTape] == 0) touched_.push_back(EmptySpace::kFullTape);
  for (const uint32_t t : touched_) {
    const double c = double(count_[t]), len = double(tapes[t]->code.size());
    group_[t] = t == EmptySpace::kFullTape || len * (kDispatch + c) <= c * full_cost_ ? t : EmptySpace::kFullTape;
    if (group_[t] != t) count_[EmptySpace::kFullTape] += count_[t], count_[t] = 0;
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
    const size_t q = count_[group_[t]]++;
    gx_[q] = x[i], gy_[q] = y[i], gz_[q] = z[i], where_[q] = uint32_t(i);
  }
  size_t first = 0;
  for (const uint32_t t : touched_) {
    if (group_[t] != t) continue;  // its points are in the full tape's group
    const size_t end = count_[t];
    if (end == first) continue;
    float* v = values_.data() + first;
    PointEvaluator* ev = &full;
    if (t != EmptySpace::kFullTape) {
      if (!zone_evaluators_[t]) zone_evaluators_[t] = make_point_evaluator(*tapes[t]);
      ev = zone_evaluators_[t].get();
      pruned_samples += end - first;
    }
    ev->eval(gx_.data() + first, gy_.data() + first, gz_.data() + first, end - first, &v);
    first = end;
  }
  for (const uint32_t t : touched_) count_[t] = 0;
  for (size_t q = 0; q < at; ++q) out[where_[q]] = values_[q];
}

}  // namespace felt
