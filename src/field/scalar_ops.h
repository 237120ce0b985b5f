// The one arithmetic of FELT: each elementwise op once, in float32. The interpreter on
// plain numbers, constant folding in the field algebra and in lowering, and every
// evaluator call these, so an expression gives the same bits however it is computed.
//
// The functions are the compilers' builtins (what <cmath>'s overloads for float are in
// GCC and Clang: the same libm calls and instructions), so that this file includes
// nothing: the compiled backend compiles it into every kernel (field/compiled.cpp), and
// <cmath> was a third of a kernel's compile time.
#pragma once

namespace felt::scalar_ops {

inline float add(float a, float b) { return a + b; }
inline float sub(float a, float b) { return a - b; }
inline float mul(float a, float b) { return a * b; }
inline float div(float a, float b) { return a / b; }
inline float neg(float a) { return -a; }
inline float abs(float a) { return __builtin_fabsf(a); }
inline float sqrt(float a) { return __builtin_sqrtf(a); }
inline float exp(float a) { return __builtin_expf(a); }
inline float log(float a) { return __builtin_logf(a); }
inline float sin(float a) { return __builtin_sinf(a); }
inline float cos(float a) { return __builtin_cosf(a); }
inline float acos(float a) { return __builtin_acosf(a); }
inline float asin(float a) { return __builtin_asinf(a); }
inline float tan(float a) { return __builtin_tanf(a); }
inline float floor(float a) { return __builtin_floorf(a); }
inline float atan2(float a, float b) { return __builtin_atan2f(a, b); }
inline float mod(float a, float b) { return a - b * __builtin_floorf(a / b); }
inline float sign(float a) { return a > 0 ? 1.0f : (a < 0 ? -1.0f : 0.0f); }
inline float mask(float a) { return a >= 0 ? 1.0f : 0.0f; }
inline float pow(float a, float b) { return __builtin_powf(a, b); }
inline float min(float a, float b) { return b < a ? b : a; }
inline float max(float a, float b) { return b > a ? b : a; }
inline float select(float c, float a, float b) { return c >= 0 ? a : b; }

}  // namespace felt::scalar_ops
