// Worley noise eight lanes at a time where the CPU has AVX2 (noise/worley.h).
//
// Each lane runs the scalar search of noise/worley.cpp exactly: the same cells in the
// same order, each skipped under the same test against the lane's own best so far (a
// lane that would skip a cell is masked out of it, and a cell every lane skips is not
// computed), the same hashes, and the same float operations in their order. So the
// nearest point, and every bit of the value and gradient, are the scalar search's.
#include <immintrin.h>

#include <cmath>

#include "noise/worley.h"
#include "util/avx2_lanes.h"
#include "util/cpu.h"

namespace felt {

namespace {

// mix32 and hash32 of math/hash_rng.h, lane by lane (32-bit products wrap alike).
__attribute__((target("avx2"))) inline __m256i mix8(__m256i x) {
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(int32_t(0x7feb352dU)));
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 15));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(int32_t(0x846ca68bU)));
  return _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
}
__attribute__((target("avx2"))) inline __m256i hash8(__m256i seed, __m256i a) {
  return mix8(_mm256_xor_si256(seed, mix8(_mm256_add_epi32(a, _mm256_set1_epi32(int32_t(0x9e3779b9U))))));
}
// unit_float(mix32(h ^ k)) + d: a feature point's coordinate in the cell at offset d.
__attribute__((target("avx2"))) inline __m256 feature8(__m256i h, uint32_t k, float d) {
  const __m256i m = mix8(_mm256_xor_si256(h, _mm256_set1_epi32(int32_t(k))));
  const __m256 u = _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_srli_epi32(m, 8)), _mm256_set1_ps(1.0f / 16777216.0f));
  return _mm256_add_ps(_mm256_set1_ps(d), u);
}
// gap2(f, d) of the scalar search: the squared distance to the cell at offset d's face.
__attribute__((target("avx2"))) inline __m256 gap8(__m256 f, int d) {
  if (d == 0) return _mm256_setzero_ps();
  const __m256 g = d < 0 ? _mm256_add_ps(f, _mm256_set1_ps(float(-d - 1))) : _mm256_sub_ps(_mm256_set1_ps(float(d)), f);
  return _mm256_mul_ps(g, g);
}

__attribute__((target("avx2"))) size_t worley_avx2(uint32_t seed, int order, const float* xs, const float* ys,
                                                   const float* zs, size_t n, float* const* out) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256i vseed = _mm256_set1_epi32(int32_t(seed));
  size_t p = 0;
  for (; p + 8 <= n; p += 8) {
    __m256 x = _mm256_loadu_ps(xs + p), y = _mm256_loadu_ps(ys + p), z = _mm256_loadu_ps(zs + p);
    // The scalar search returns zeros beyond |coordinate| 1e7 and at non-finite ones
    // (NaN fails the comparison too); those lanes search from 0 and are zeroed.
    const __m256 valid = within8(x, y, z, 1e7f);
    x = _mm256_and_ps(x, valid), y = _mm256_and_ps(y, valid), z = _mm256_and_ps(z, valid);
    const __m256 flx = _mm256_floor_ps(x), fly = _mm256_floor_ps(y), flz = _mm256_floor_ps(z);
    const __m256i cx = _mm256_cvttps_epi32(flx), cy = _mm256_cvttps_epi32(fly), cz = _mm256_cvttps_epi32(flz);
    const __m256 fx = _mm256_sub_ps(x, _mm256_cvtepi32_ps(cx)), fy = _mm256_sub_ps(y, _mm256_cvtepi32_ps(cy)),
                 fz = _mm256_sub_ps(z, _mm256_cvtepi32_ps(cz));
    __m256 best = _mm256_set1_ps(1e30f), px = zero, py = zero, pz = zero;
    for (int dz = -2; dz <= 2; ++dz) {
      const __m256 gz = gap8(fz, dz);
      const __m256 in_z = _mm256_cmp_ps(gz, best, _CMP_LT_OQ);  // the scalar's !(gz >= best)
      if (_mm256_movemask_ps(in_z) == 0) continue;
      const __m256i hz = _mm256_add_epi32(cz, _mm256_set1_epi32(dz));
      for (int dy = -2; dy <= 2; ++dy) {
        const __m256 gy = _mm256_add_ps(gz, gap8(fy, dy));
        const __m256 in_y = _mm256_and_ps(in_z, _mm256_cmp_ps(gy, best, _CMP_LT_OQ));
        if (_mm256_movemask_ps(in_y) == 0) continue;
        const __m256i hy = _mm256_add_epi32(cy, _mm256_set1_epi32(dy));
        for (int dx = -2; dx <= 2; ++dx) {
          const __m256 in = _mm256_and_ps(in_y, _mm256_cmp_ps(_mm256_add_ps(gy, gap8(fx, dx)), best, _CMP_LT_OQ));
          if (_mm256_movemask_ps(in) == 0) continue;
          const __m256i hx = _mm256_add_epi32(cx, _mm256_set1_epi32(dx));
          const __m256i h = hash8(hash8(hash8(vseed, hx), hy), hz);
          const __m256 ex = _mm256_sub_ps(fx, feature8(h, 0x1u, float(dx)));
          const __m256 ey = _mm256_sub_ps(fy, feature8(h, 0x2u, float(dy)));
          const __m256 ez = _mm256_sub_ps(fz, feature8(h, 0x3u, float(dz)));
          const __m256 d2 =
              _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ex, ex), _mm256_mul_ps(ey, ey)), _mm256_mul_ps(ez, ez));
          const __m256 nearer = _mm256_and_ps(in, _mm256_cmp_ps(d2, best, _CMP_LT_OQ));
          best = _mm256_blendv_ps(best, d2, nearer);
          px = _mm256_blendv_ps(px, ex, nearer);
          py = _mm256_blendv_ps(py, ey, nearer);
          pz = _mm256_blendv_ps(pz, ez, nearer);
        }
      }
    }
    const __m256 d = _mm256_sqrt_ps(best);
    _mm256_storeu_ps(out[0] + p, _mm256_and_ps(d, valid));
    if (order == 0) continue;
    // The gradient (x - p) / d, 0 where d is 0 (on a feature point) as in the scalar.
    const __m256 slope = _mm256_and_ps(valid, _mm256_cmp_ps(d, zero, _CMP_NEQ_UQ));
    _mm256_storeu_ps(out[1] + p, _mm256_and_ps(_mm256_div_ps(px, d), slope));
    _mm256_storeu_ps(out[2] + p, _mm256_and_ps(_mm256_div_ps(py, d), slope));
    _mm256_storeu_ps(out[3] + p, _mm256_and_ps(_mm256_div_ps(pz, d), slope));
  }
  return p;
}

}  // namespace

size_t worley_noise_batch_avx2(uint32_t seed, int order, const float* x, const float* y, const float* z, size_t n,
                               float* const* out) {
  if (!cpu_has_avx2() || order > 1) return 0;
  return worley_avx2(seed, order, x, y, z, n, out);
}

}  // namespace felt
