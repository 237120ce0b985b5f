// The trilinear hot path of cacheread at eight lanes (grid/sampler_avx2.cpp).
#pragma once

#include <cstddef>

#include "grid/grid_data.h"

namespace felt {

// Trilinear values of a dense scalar grid whose outside is its background, for the
// points [0, m) where m is the returned count: the largest multiple of eight up to n
// where the CPU has AVX2, else 0. The same bits as the scalar loop in grid/sampler.cpp
// (Sampler.Avx2TrilinearGivesTheScalarBitsLaneByLane); the caller does the rest.
size_t sample_linear_scalar_dense_avx2(const GridData& g, const float* x, const float* y, const float* z, size_t n,
                                       float* out);

}  // namespace felt
