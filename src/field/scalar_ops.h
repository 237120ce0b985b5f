// The one arithmetic of FELT: each elementwise op once, in float32. The interpreter on
// plain numbers, constant folding in the field algebra and in lowering, and every
// evaluator call these, so an expression gives the same bits however it is computed.
#pragma once

#include <cmath>

namespace felt::scalar_ops {

inline float add(float a, float b) { return a + b; }
inline float sub(float a, float b) { return a - b; }
inline float mul(float a, float b) { return a * b; }
inline float div(float a, float b) { return a / b; }
inline float neg(float a) { return -a; }
inline float abs(float a) { return std::fabs(a); }
inline float sqrt(float a) { return std::sqrt(a); }
inline float exp(float a) { return std::exp(a); }
inline float log(float a) { return std::log(a); }
inline float sin(float a) { return std::sin(a); }
inline float cos(float a) { return std::cos(a); }
inline float acos(float a) { return std::acos(a); }
inline float asin(float a) { return std::asin(a); }
inline float tan(float a) { return std::tan(a); }
inline float floor(float a) { return std::floor(a); }
inline float atan2(float a, float b) { return std::atan2(a, b); }
inline float mod(float a, float b) { return a - b * std::floor(a / b); }
inline float sign(float a) { return a > 0 ? 1.0f : (a < 0 ? -1.0f : 0.0f); }
inline float mask(float a) { return a >= 0 ? 1.0f : 0.0f; }
inline float pow(float a, float b) { return std::pow(a, b); }
inline float min(float a, float b) { return b < a ? b : a; }
inline float max(float a, float b) { return b > a ? b : a; }
inline float select(float c, float a, float b) { return c >= 0 ? a : b; }

}  // namespace felt::scalar_ops
