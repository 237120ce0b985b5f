// What the CPU can do, asked once: the hand-vectorized kernels (Perlin noise, trilinear
// gathers) and the compiled backend's flags choose their instruction set by it.
#pragma once

namespace felt {

inline bool cpu_has_avx2() {
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return yes;
}

}  // namespace felt
