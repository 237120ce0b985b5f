// The hot paths of cacheread at eight lanes (grid/sampler_avx2.cpp).
#pragma once

#include <cstddef>

#include "grid/grid_data.h"

namespace felt {

// Trilinear values of a dense scalar grid whose outside is its background, for the
// points [0, m) where m is the returned count: the largest multiple of eight up to n
// where the CPU has AVX2, else 0. The same bits as the scalar loop in grid/sampler.cpp
// (Cache.Avx2KernelsGiveTheScalarBitsLaneByLane); the caller does the rest.
size_t sample_linear_scalar_dense_avx2(const GridData& g, const float* x, const float* y, const float* z, size_t n,
                                       float* out);

// The same for trilinear values and their world gradients (out[0] the values, out[1-3]
// d/dx, d/dy, d/dz) where every axis has two cells or more.
size_t sample_linear_gradient_scalar_dense_avx2(const GridData& g, const float* x, const float* y, const float* z,
                                                size_t n, float* const* out);

// The same for Catmull-Rom values of a dense scalar grid whose outside is its background
// or periodic, where every axis has four cells or more.
size_t sample_cubic_scalar_dense_avx2(const GridData& g, const float* x, const float* y, const float* z, size_t n,
                                      float* out);

}  // namespace felt
