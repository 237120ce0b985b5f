// What the CPU can do, asked once: the hand-vectorized kernels (Perlin noise at eight or
// sixteen lanes, trilinear gathers) and the compiled backend's flags choose their
// instruction set by it. FELT_SIMD=scalar|avx2 (or set_simd_limit) caps it, so that one
// machine can measure and test every path; results are the same bits on each.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>

namespace felt {

enum class Simd { Scalar, Avx2, Avx512 };

namespace detail {
inline Simd simd_of_cpu() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return Simd::Avx512;
  return __builtin_cpu_supports("avx2") ? Simd::Avx2 : Simd::Scalar;
}
inline std::atomic<int>& simd_limit() {
  static std::atomic<int> limit{[] {
    const char* env = std::getenv("FELT_SIMD");
    if (env && std::strcmp(env, "scalar") == 0) return int(Simd::Scalar);
    if (env && std::strcmp(env, "avx2") == 0) return int(Simd::Avx2);
    return int(Simd::Avx512);
  }()};
  return limit;
}
}  // namespace detail

// The widest instruction set both the CPU and the limit allow.
inline Simd simd_level() {
  static const Simd cpu = detail::simd_of_cpu();
  return Simd(std::min(int(cpu), detail::simd_limit().load(std::memory_order_relaxed)));
}
inline void set_simd_limit(Simd s) { detail::simd_limit().store(int(s)); }

inline bool cpu_has_avx2() { return simd_level() >= Simd::Avx2; }
inline bool cpu_has_avx512f() { return simd_level() >= Simd::Avx512; }

}  // namespace felt
