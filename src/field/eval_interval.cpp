// Interval arithmetic over the tape. The bounds are of what the batch evaluator computes
// in float, not of exact real values. Every rule is conservative: it may widen, never
// narrow, and it tracks where NaN can arise, so that consumers may trust `hi <= 0`.
#include "field/eval_interval.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "field/leaf.h"
#include "field/prune.h"

namespace felt {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kPi = 3.14159265358979323846;

bool has_nan_bound(Interval a) { return std::isnan(a.lo) || std::isnan(a.hi); }
bool infinite(Interval a) { return std::isinf(a.lo) || std::isinf(a.hi); }
bool contains_zero(Interval a) { return a.lo <= 0 && a.hi >= 0; }

// Arithmetic on bounds that may be infinite: a NaN bound (inf - inf, 0 * inf) means
// the result can be anything.
Bound fixed(Interval v, bool nan) {
  if (has_nan_bound(v)) return {Interval::everything(), true};
  return {v, nan};
}

// Bounds of a monotone (or piecewise monotone, via `lo`/`hi` in double) function,
// widened by a relative 2^-20 to cover the library's rounding.
Interval widened(double lo, double hi) {
  auto down = [](double v) { return std::isinf(v) ? v : v - 1e-6 * std::fabs(v) - 1e-37; };
  auto up = [](double v) { return std::isinf(v) ? v : v + 1e-6 * std::fabs(v) + 1e-37; };
  return {float(down(lo)), float(up(hi))};
}

// +, -, * and / need no widening: round-to-nearest is monotone, so the float result at
// any point of the box lies between the float results at the extreme corners, which is
// what these compute (the batch evaluator rounds the same way).
Interval corners(float a, float b, float c, float d) { return {std::min({a, b, c, d}), std::max({a, b, c, d})}; }

Bound add(const Bound& a, const Bound& b) {
  const bool nan = a.nan || b.nan || (a.v.hi == kInf && b.v.lo == -kInf) || (a.v.lo == -kInf && b.v.hi == kInf);
  return fixed({a.v.lo + b.v.lo, a.v.hi + b.v.hi}, nan);
}
Bound sub(const Bound& a, const Bound& b) {
  const bool nan = a.nan || b.nan || (a.v.hi == kInf && b.v.hi == kInf) || (a.v.lo == -kInf && b.v.lo == -kInf);
  return fixed({a.v.lo - b.v.hi, a.v.hi - b.v.lo}, nan);
}
Bound mul(const Bound& a, const Bound& b) {
  // 0 * inf is NaN; corner products that are NaN make fixed() give up.
  const bool zero_inf = (contains_zero(a.v) && infinite(b.v)) || (contains_zero(b.v) && infinite(a.v));
  return fixed(corners(a.v.lo * b.v.lo, a.v.lo * b.v.hi, a.v.hi * b.v.lo, a.v.hi * b.v.hi), a.nan || b.nan || zero_inf);
}
// a * a: one value, so never negative (mul would pair a's two ends: [-1, 1]^2 is
// [-1, 1], where squares give [0, 1]). Rounding is monotone in |a|, so the float square
// lies between those of the ends, or is 0 where a straddles it; never NaN unless a is.
Bound square(const Bound& a) {
  const float lo2 = a.v.lo * a.v.lo, hi2 = a.v.hi * a.v.hi;
  if (contains_zero(a.v)) return {{0.0f, std::max(lo2, hi2)}, a.nan};
  return {{std::min(lo2, hi2), std::max(lo2, hi2)}, a.nan};
}
Bound div(const Bound& a, const Bound& b) {
  const bool nan = a.nan || b.nan || (contains_zero(a.v) && contains_zero(b.v)) || (infinite(a.v) && infinite(b.v));
  if (contains_zero(b.v)) return {Interval::everything(), nan};
  return fixed(corners(a.v.lo / b.v.lo, a.v.lo / b.v.hi, a.v.hi / b.v.lo, a.v.hi / b.v.hi), nan);
}

Bound sqrt_bound(const Bound& a) {
  const bool nan = a.nan || a.v.lo < 0;
  if (a.v.hi < 0) return {Interval(0), true};
  return {widened(std::sqrt(std::max(double(a.v.lo), 0.0)), std::sqrt(double(a.v.hi))), nan};
}
// acos decreases on [-1, 1]; beyond it is NaN.
Bound acos_bound(const Bound& a) {
  const bool nan = a.nan || a.v.lo < -1 || a.v.hi > 1;
  if (a.v.lo > 1 || a.v.hi < -1) return {Interval(0), true};
  return {widened(std::acos(std::min(double(a.v.hi), 1.0)), std::acos(std::max(double(a.v.lo), -1.0))), nan};
}
Bound exp_bound(const Bound& a) { return {widened(std::exp(double(a.v.lo)), std::exp(double(a.v.hi))), a.nan}; }
Bound log_bound(const Bound& a) {
  const bool nan = a.nan || a.v.lo < 0;
  if (a.v.hi < 0) return {Interval(0), true};
  return {widened(std::log(std::max(double(a.v.lo), 0.0)), std::log(double(a.v.hi))), nan};
}

// sin over [lo, hi]: the end values, plus +-1 where a crest or trough lies inside.
Bound sin_bound(const Bound& a, double phase) {
  if (infinite(a.v)) return {Interval(-1, 1), true};
  const double lo = double(a.v.lo) + phase, hi = double(a.v.hi) + phase;
  if (hi - lo >= 2 * kPi) return {Interval(-1, 1), a.nan};
  double l = std::min(std::sin(lo), std::sin(hi)), h = std::max(std::sin(lo), std::sin(hi));
  // Crests at pi/2 + 2 pi k, troughs at -pi/2 + 2 pi k.
  if (std::ceil((lo - kPi / 2) / (2 * kPi)) <= std::floor((hi - kPi / 2) / (2 * kPi))) h = 1;
  if (std::ceil((lo + kPi / 2) / (2 * kPi)) <= std::floor((hi + kPi / 2) / (2 * kPi))) l = -1;
  const Interval w = widened(l, h);
  return {Interval(std::max(w.lo, -1.0f), std::min(w.hi, 1.0f)), a.nan};
}

// asin increases on [-1, 1]; beyond it is NaN.
Bound asin_bound(const Bound& a) {
  const bool nan = a.nan || a.v.lo < -1 || a.v.hi > 1;
  if (a.v.lo > 1 || a.v.hi < -1) return {Interval(0), true};
  return {widened(std::asin(std::max(double(a.v.lo), -1.0)), std::asin(std::min(double(a.v.hi), 1.0))), nan};
}

// tan increases between its poles at pi/2 + k pi; a box across one reaches everything.
Bound tan_bound(const Bound& a) {
  if (infinite(a.v)) return {Interval::everything(), true};
  const double lo = a.v.lo, hi = a.v.hi;
  if (std::floor((lo + kPi / 2) / kPi) != std::floor((hi + kPi / 2) / kPi)) return {Interval::everything(), a.nan};
  return {widened(std::tan(lo), std::tan(hi)), a.nan};
}

// floor is monotone and exact.
Bound floor_bound(const Bound& a) { return {Interval(std::floor(a.v.lo), std::floor(a.v.hi)), a.nan}; }

// atan2(a, b) is the angle of the point (b, a): continuous except across the cut
// {b <= 0, a = 0}, and over a box that misses the cut (and so the origin) the angle
// seen from the origin is spanned by the box's corners.
Bound atan2_bound(const Bound& a, const Bound& b) {
  const bool nan = a.nan || b.nan;
  if (b.v.lo <= 0 && a.v.lo <= 0 && a.v.hi >= 0) return {widened(-kPi, kPi), nan};
  double l = kPi, h = -kPi;
  for (float y : {a.v.lo, a.v.hi})
    for (float x : {b.v.lo, b.v.hi}) {
      const double t = std::atan2(double(y), double(x));
      l = std::min(l, t);
      h = std::max(h, t);
    }
  return {widened(l, h), nan};
}

// mod(a, b) = a - b floor(a / b) lies in [0, b] for b > 0 and [b, 0] for b < 0, up to
// the rounding of a / b (an a / b that rounds up to an integer leaves a - b k a few
// ulps of a below 0); NaN for b = 0 or an infinite a.
Bound mod_bound(const Bound& a, const Bound& b) {
  const bool nan = a.nan || b.nan || infinite(a.v) || contains_zero(b.v);
  if (contains_zero(b.v) || infinite(b.v)) return {Interval::everything(), true};
  const float slack = 1e-6f * std::max({std::fabs(a.v.lo), std::fabs(a.v.hi), std::fabs(b.v.lo), std::fabs(b.v.hi)});
  if (b.v.lo > 0) return {Interval(-slack, b.v.hi + slack), nan};
  return {Interval(b.v.lo - slack, slack), nan};
}

Bound pow_bound(const Bound& a, const Bound& b) {
  const bool nan_in = a.nan || b.nan;
  if (a.v.lo >= 0) {
    // A base that may be zero may be -0, and pow(-0, y < 0) is -inf for an odd integer y
    // but +inf for any other: no corner order holds (the region fuzzer found it).
    if (a.v.lo == 0 && b.v.lo < 0) return {Interval::everything(), nan_in};
    // For a >= 0, pow is monotone in a for fixed b and in b for fixed a: the corners
    // bound it (pow(0, 0) = 1 lies between the corners' 0 and inf).
    double l = kInf, h = -kInf;
    for (float x : {a.v.lo, a.v.hi})
      for (float y : {b.v.lo, b.v.hi}) {
        const double v = std::pow(double(x), double(y));
        if (std::isnan(v)) return {Interval::everything(), true};
        l = std::min(l, v);
        h = std::max(h, v);
      }
    if (contains_zero(b.v)) l = std::min(l, 1.0), h = std::max(h, 1.0);
    return {widened(l, h), nan_in};
  }
  // A negative base: exact for a constant integer exponent, else anything.
  if (b.v.lo == b.v.hi && std::floor(b.v.lo) == b.v.lo && std::fabs(b.v.lo) < 1e6f) {
    const double e = b.v.lo;
    const bool even = std::fmod(e, 2.0) == 0;
    if (e < 0 && contains_zero(a.v)) return {Interval::everything(), nan_in};
    double l = std::pow(double(a.v.lo), e), h = std::pow(double(a.v.hi), e);
    if (l > h) std::swap(l, h);
    if (even && contains_zero(a.v)) l = e > 0 ? 0 : l, h = std::max(h, std::pow(double(std::max(-a.v.lo, a.v.hi)), e));
    if (e == 0) l = h = 1;
    return {widened(l, h), nan_in};
  }
  return {Interval::everything(), true};
}

// min(a, b) = b < a ? b : a: a NaN a is returned as is; a NaN b returns a.
Bound min_bound(const Bound& a, const Bound& b) {
  Interval v = min(a.v, b.v);
  if (b.nan) v = hull(v, a.v);
  return {v, a.nan};
}
Bound max_bound(const Bound& a, const Bound& b) {
  Interval v = max(a.v, b.v);
  if (b.nan) v = hull(v, a.v);
  return {v, a.nan};
}

// select(c, a, b) = c >= 0 ? a : b, NaN choosing b.
Bound select_bound(const Bound& c, const Bound& a, const Bound& b) {
  if (c.v.lo >= 0 && !c.nan) return a;
  if (c.v.hi < 0) return b;
  return {hull(a.v, b.v), a.nan || b.nan};
}

// sign and mask: NaN gives 0.
Bound sign_bound(const Bound& a) {
  float lo = a.v.lo > 0 ? 1.0f : (a.v.lo < 0 ? -1.0f : 0.0f), hi = a.v.hi > 0 ? 1.0f : (a.v.hi < 0 ? -1.0f : 0.0f);
  if (a.nan) lo = std::min(lo, 0.0f), hi = std::max(hi, 0.0f);
  return {Interval(lo, hi), false};
}
Bound mask_bound(const Bound& a) {
  float lo = a.v.lo >= 0 ? 1.0f : 0.0f, hi = a.v.hi >= 0 ? 1.0f : 0.0f;
  if (a.nan) lo = 0;
  return {Interval(lo, hi), false};
}

}  // namespace

IntervalEvaluator::IntervalEvaluator(const Tape& program) : program_(&program), regs_(program.register_count) {}

void IntervalEvaluator::eval(Interval x, Interval y, Interval z, Bound* out, Choice* choices) {
  const Tape& p = *program_;
  Bound* R = regs_.data();
  const Bound everything{Interval::everything(), true};
  for (size_t k = 0; k < p.code.size(); ++k) {
    const Instr& ins = p.code[k];
    const Bound& a = R[ins.in[0]];
    const Bound& b = R[ins.in[1]];
    const Bound& c = R[ins.in[2]];
    if (choices) choices[k] = decidable(ins.op) ? decide(ins.op, a, b) : Choice::Keep;
    Bound r;
    switch (ins.op) {
      case TapeOp::Input: {
        const Interval v = ins.imm == 0 ? x : (ins.imm == 1 ? y : z);
        r = {v, has_nan_bound(v)};
        break;
      }
      case TapeOp::Const: r = std::isnan(ins.imm) ? everything : Bound{Interval(ins.imm), false}; break;
      case TapeOp::Add: r = add(a, b); break;
      case TapeOp::Sub: r = sub(a, b); break;
      case TapeOp::Mul: r = ins.in[0] == ins.in[1] ? square(a) : mul(a, b); break;
      case TapeOp::Div: r = div(a, b); break;
      case TapeOp::Neg: r = {-a.v, a.nan}; break;
      case TapeOp::Abs: r = {abs(a.v), a.nan}; break;
      case TapeOp::Sqrt: r = sqrt_bound(a); break;
      case TapeOp::Acos: r = acos_bound(a); break;
      case TapeOp::Asin: r = asin_bound(a); break;
      case TapeOp::Tan: r = tan_bound(a); break;
      case TapeOp::Floor: r = floor_bound(a); break;
      case TapeOp::Atan2: r = atan2_bound(a, b); break;
      case TapeOp::Mod: r = mod_bound(a, b); break;
      case TapeOp::Exp: r = exp_bound(a); break;
      case TapeOp::Log: r = log_bound(a); break;
      case TapeOp::Sin: r = sin_bound(a, 0); break;
      case TapeOp::Cos: r = sin_bound(a, kPi / 2); break;
      case TapeOp::Sign: r = sign_bound(a); break;
      case TapeOp::Mask: r = mask_bound(a); break;
      case TapeOp::Pow: r = pow_bound(a, b); break;
      case TapeOp::Min: r = min_bound(a, b); break;
      case TapeOp::Max: r = max_bound(a, b); break;
      case TapeOp::Select: r = select_bound(a, b, c); break;
      case TapeOp::Leaf: {
        // The leaf bounds its values; derivatives are not bounded (no consumer needs
        // them yet).
        const Leaf& leaf = *p.leaves[ins.aux];
        Bound values[3];
        leaf.bounds(a, b, c, values);
        for (int j = 0; j < ins.nout; ++j)
          R[p.multi_out[ins.dst + size_t(j)]] = j < leaf.components() ? values[j] : everything;
        continue;
      }
    }
    R[ins.dst] = r;
  }
  for (size_t k = 0; k < p.outputs.size(); ++k) out[k] = R[p.outputs[k]];
}

}  // namespace felt
