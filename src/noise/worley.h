// Worley (cellular) noise: distance to the nearest of one random feature point per unit
// cell, with exact derivatives.
#pragma once

#include <cstddef>
#include <cstdint>

namespace felt {

// Writes 1, 4 or 10 values (leaf_output_count(1, order)) for order 0, 1, 2. The search is
// exact: every cell that could hold a nearer point than the best found is visited.
void worley_noise(uint32_t seed, float x, float y, float z, int order, float* out);

// The same for the points [0, m), values (order 0) or values and gradients (order 1: out[0]
// the values, out[1-3] the gradient), eight lanes at a time, where m is the returned
// count: the largest multiple of eight up to n where the CPU has AVX2 and order <= 1,
// else 0. The scalar search's bits (Worley.BatchKernelGivesTheScalarBitsLaneByLane); the
// caller does the rest.
size_t worley_noise_batch_avx2(uint32_t seed, int order, const float* x, const float* y, const float* z, size_t n,
                               float* const* out);

}  // namespace felt
