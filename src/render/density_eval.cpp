// Constant zones, zones' tapes, the full tape: the density at march points.
#include "render/density_eval.h"

#include <chrono>

namespace felt {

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
    evaluators_.of(*full_).eval(x, y, z, n, out);
  } else {
    evaluate_grouped(x, y, z, n, out[0]);
  }
  seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void DensityEval::evaluate_grouped(const float* x, const float* y, const float* z, size_t n, float* out) {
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

}  // namespace felt
