// Closed float intervals with conservative arithmetic, for bounding fields over boxes.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace felt {

// [lo, hi]. Rounding is not directed; bounds are widened by one ulp where an operation
// rounds, which is enough for culling (the only use).
struct Interval {
  float lo = 0, hi = 0;

  constexpr Interval() = default;
  constexpr Interval(float v) : lo(v), hi(v) {}  // NOLINT: a point is an interval
  constexpr Interval(float l, float h) : lo(l), hi(h) {}
  static constexpr Interval everything() {
    return {-std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity()};
  }
  constexpr bool contains(float v) const { return lo <= v && v <= hi; }
  constexpr float width() const { return hi - lo; }
};

// Bounds of one scalar over a box: every non-NaN value the batch evaluator can return
// at a point of the box lies in `v`; `nan` is set when some point may give NaN.
struct Bound {
  Interval v;
  bool nan = false;
};

namespace interval_detail {
inline float down(float v) { return std::nextafter(v, -std::numeric_limits<float>::infinity()); }
inline float up(float v) { return std::nextafter(v, std::numeric_limits<float>::infinity()); }
}  // namespace interval_detail

inline Interval operator+(Interval a, Interval b) {
  return {interval_detail::down(a.lo + b.lo), interval_detail::up(a.hi + b.hi)};
}
inline Interval operator-(Interval a, Interval b) {
  return {interval_detail::down(a.lo - b.hi), interval_detail::up(a.hi - b.lo)};
}
inline Interval operator-(Interval a) { return {-a.hi, -a.lo}; }
inline Interval operator*(Interval a, Interval b) {
  const float p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {interval_detail::down(*std::min_element(p, p + 4)), interval_detail::up(*std::max_element(p, p + 4))};
}
// Division by an interval containing zero is everything.
inline Interval operator/(Interval a, Interval b) {
  if (b.lo <= 0 && b.hi >= 0) return Interval::everything();
  return a * Interval(interval_detail::down(1 / b.hi), interval_detail::up(1 / b.lo));
}
inline Interval min(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)}; }
inline Interval max(Interval a, Interval b) { return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)}; }
inline Interval hull(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }
inline Interval abs(Interval a) {
  if (a.lo >= 0) return a;
  if (a.hi <= 0) return -a;
  return {0, std::max(-a.lo, a.hi)};
}
inline Interval square(Interval a) {
  const Interval m = abs(a);
  return {interval_detail::down(m.lo * m.lo), interval_detail::up(m.hi * m.hi)};
}
// sqrt of the non-negative part; an entirely negative interval gives NaN bounds.
inline Interval sqrt(Interval a) {
  return {interval_detail::down(std::sqrt(std::max(a.lo, 0.0f))), interval_detail::up(std::sqrt(a.hi))};
}

}  // namespace felt
