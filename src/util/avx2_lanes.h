// Lane masks the eight-lane kernels share (noise/perlin_batch.cpp, noise/worley_batch.cpp,
// grid/sampler_avx2.cpp): which lanes the scalar code would compute rather than return
// a fixed value for.
#pragma once

#include <immintrin.h>

namespace felt {

// All ones in the lanes where |x|, |y| and |z| are at most `limit` (NaN never is).
__attribute__((target("avx2"))) inline __m256 within8(__m256 x, __m256 y, __m256 z, float limit) {
  const __m256 magnitude = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff)), l = _mm256_set1_ps(limit);
  return _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(_mm256_and_ps(x, magnitude), l, _CMP_LE_OQ),
                                     _mm256_cmp_ps(_mm256_and_ps(y, magnitude), l, _CMP_LE_OQ)),
                       _mm256_cmp_ps(_mm256_and_ps(z, magnitude), l, _CMP_LE_OQ));
}

}  // namespace felt
