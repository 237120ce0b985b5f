// Counter-based random numbers: a pure function of (seed, counters), so results never
// depend on thread count or evaluation order.
#pragma once

#include <cstdint>

namespace felt {

// A strong 32-bit integer mixer (lowbias32 by C. Wellons).
constexpr uint32_t mix32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

constexpr uint32_t hash32(uint32_t seed, uint32_t a) { return mix32(seed ^ mix32(a + 0x9e3779b9U)); }
constexpr uint32_t hash32(uint32_t seed, uint32_t a, uint32_t b) { return hash32(hash32(seed, a), b); }
constexpr uint32_t hash32(uint32_t seed, uint32_t a, uint32_t b, uint32_t c) {
  return hash32(hash32(hash32(seed, a), b), c);
}

// Uniform in [0, 1) with 24 random bits.
constexpr float unit_float(uint32_t h) { return float(h >> 8) * (1.0f / 16777216.0f); }

}  // namespace felt
