// Perlin's improved noise (2002) with analytic gradient and Hessian.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace felt {

// The reference permutation of Perlin's paper, doubled.
const std::array<uint8_t, 512>& perlin_reference_permutation();

// Writes 1, 4 or 10 values (leaf_output_count(1, order)) for order 0, 1, 2.
// The noise is zero at every integer lattice point and has period 256.
void perlin_noise(const std::array<uint8_t, 512>& perm, float x, float y, float z, int order, float* out);
// Only the derivatives of that (out[1] on; out[0] untouched): a batch takes the values
// from perlin_noise_batch, eight lanes at a time, and these point by point.
void perlin_derivatives(const std::array<uint8_t, 512>& perm, float x, float y, float z, int order, float* out);

// Value only: the fast path used by value-only tapes and hand-written baselines.
float perlin_noise(const std::array<uint8_t, 512>& perm, float x, float y, float z);
// The value at n points, the same bits as perlin_noise at each: eight lanes at a time
// where the CPU has AVX2 (noise/perlin_batch.cpp). `pairs` is perlin_pairs(perm).
void perlin_noise_batch(const std::array<uint8_t, 512>& perm, const std::array<int32_t, 512>& pairs, const float* x,
                        const float* y, const float* z, size_t n, float* out);
// The gradient perlin_derivatives gives at order 1 (out[1..3]), the same bits, eight
// lanes at a time where the CPU has AVX2.
void perlin_gradient_batch(const std::array<uint8_t, 512>& perm, const std::array<int32_t, 512>& pairs, const float* x,
                           const float* y, const float* z, size_t n, float* gx, float* gy, float* gz);
// perm[k] | perm[k + 1] << 16 (k + 1 wrapping), so one gather reads both.
std::array<int32_t, 512> perlin_pairs(const std::array<uint8_t, 512>& perm);

// Guaranteed bounds of perlin_noise over the box [x0, x1] x [y0, y1] x [z0, z1]: the
// interval extension of the noise's formula in each lattice cell the box touches (at
// most 8; a larger or non-finite box gets the global bound). Writes lo <= hi.
void perlin_bounds(const std::array<uint8_t, 512>& perm, const float box_lo[3], const float box_hi[3], float& lo,
                   float& hi);

}  // namespace felt
