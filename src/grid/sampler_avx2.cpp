// cacheread's hot path, trilinear values of a dense scalar grid, eight lanes at a time
// where the CPU has AVX2 (grid/sampler_avx2.h).
//
// Each lane performs exactly the operations of the scalar loop in grid/sampler.cpp, in
// its order (no FMA: the build never contracts): the affine index map, std::clamp as two
// blends (max/min instructions differ from it at -0), truncation, the three lerps. The
// eight taps are gathered; lanes outside the cells gather cell 0 and are then replaced
// by the background, or NaN at a NaN position.
#include "grid/sampler_avx2.h"

#include <immintrin.h>

#include <cmath>
#include <cstdint>

#include "util/cpu.h"

namespace felt {

namespace {

// std::clamp(v, lo, hi) = v < lo ? lo : (hi < v ? hi : v), lane by lane.
__attribute__((target("avx2"))) inline __m256 clamp8(__m256 v, __m256 lo, __m256 hi) {
  const __m256 a = _mm256_blendv_ps(v, lo, _mm256_cmp_ps(v, lo, _CMP_LT_OQ));
  return _mm256_blendv_ps(a, hi, _mm256_cmp_ps(hi, a, _CMP_LT_OQ));
}

// t.a.m[r][0] * x + t.a.m[r][1] * y + t.a.m[r][2] * z + t.b[r], in that order.
__attribute__((target("avx2"))) inline __m256 index8(const Domain::Affine& t, int r, __m256 x, __m256 y, __m256 z) {
  const __m256 s =
      _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(t.a.m[r][0]), x), _mm256_mul_ps(_mm256_set1_ps(t.a.m[r][1]), y));
  return _mm256_add_ps(_mm256_add_ps(s, _mm256_mul_ps(_mm256_set1_ps(t.a.m[r][2]), z)), _mm256_set1_ps(t.b[r]));
}

// a + f (b - a)
__attribute__((target("avx2"))) inline __m256 lerp8(__m256 f, __m256 a, __m256 b) {
  return _mm256_add_ps(a, _mm256_mul_ps(f, _mm256_sub_ps(b, a)));
}

__attribute__((target("avx2"))) size_t sample_avx2(const GridData& g, const float* xs, const float* ys, const float* zs,
                                                   size_t n, float* out) {
  const Domain::Affine& t = g.world_to_index();
  const int64_t nx = g.nx(), ny = g.ny(), nz = g.nz();
  const int32_t sx = nx > 1 ? 1 : 0, sy = ny > 1 ? int32_t(nx) : 0, sz = nz > 1 ? int32_t(nx * ny) : 0;
  const __m256 lo = _mm256_setzero_ps(), half = _mm256_set1_ps(-0.5f);
  const __m256 lx = _mm256_set1_ps(float(nx - 1)), ly = _mm256_set1_ps(float(ny - 1)),
               lz = _mm256_set1_ps(float(nz - 1));
  const __m256 hx = _mm256_set1_ps(float(nx) - 0.5f), hy = _mm256_set1_ps(float(ny) - 0.5f),
               hz = _mm256_set1_ps(float(nz) - 0.5f);
  // The last cell a lerp starts at: n - 2, or 0 for an axis of one cell.
  const __m256i mi = _mm256_set1_epi32(nx > 1 ? int32_t(nx - 2) : 0),
                mj = _mm256_set1_epi32(ny > 1 ? int32_t(ny - 2) : 0),
                mk = _mm256_set1_epi32(nz > 1 ? int32_t(nz - 2) : 0);
  const __m256i vnx = _mm256_set1_epi32(int32_t(nx)), vny = _mm256_set1_epi32(int32_t(ny));
  const __m256 bg = _mm256_set1_ps(g.background()), nan = _mm256_set1_ps(NAN);
  const float* data = g.data();
  const __m256i tap[8] = {_mm256_setzero_si256(),     _mm256_set1_epi32(sx),          _mm256_set1_epi32(sy),
                          _mm256_set1_epi32(sy + sx), _mm256_set1_epi32(sz),          _mm256_set1_epi32(sz + sx),
                          _mm256_set1_epi32(sz + sy), _mm256_set1_epi32(sz + sy + sx)};
  size_t p = 0;
  for (; p + 8 <= n; p += 8) {
    const __m256 x = _mm256_loadu_ps(xs + p), y = _mm256_loadu_ps(ys + p), z = _mm256_loadu_ps(zs + p);
    const __m256 u = index8(t, 0, x, y, z), v = index8(t, 1, x, y, z), w = index8(t, 2, x, y, z);
    const __m256 inside = _mm256_and_ps(
        _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(u, half, _CMP_GE_OQ), _mm256_cmp_ps(u, hx, _CMP_LE_OQ)),
                      _mm256_and_ps(_mm256_cmp_ps(v, half, _CMP_GE_OQ), _mm256_cmp_ps(v, hy, _CMP_LE_OQ))),
        _mm256_and_ps(_mm256_cmp_ps(w, half, _CMP_GE_OQ), _mm256_cmp_ps(w, hz, _CMP_LE_OQ)));
    const __m256 cu = clamp8(u, lo, lx), cv = clamp8(v, lo, ly), cw = clamp8(w, lo, lz);
    // Outside lanes may hold anything (NaN, infinities): truncate them as 0.
    const __m256i i = _mm256_min_epi32(_mm256_cvttps_epi32(_mm256_and_ps(cu, inside)), mi);
    const __m256i j = _mm256_min_epi32(_mm256_cvttps_epi32(_mm256_and_ps(cv, inside)), mj);
    const __m256i k = _mm256_min_epi32(_mm256_cvttps_epi32(_mm256_and_ps(cw, inside)), mk);
    const __m256 fx = _mm256_sub_ps(cu, _mm256_cvtepi32_ps(i)), fy = _mm256_sub_ps(cv, _mm256_cvtepi32_ps(j)),
                 fz = _mm256_sub_ps(cw, _mm256_cvtepi32_ps(k));
    const __m256i base = _mm256_add_epi32(_mm256_mullo_epi32(_mm256_add_epi32(_mm256_mullo_epi32(k, vny), j), vnx), i);
    __m256 c[8];
    for (int d = 0; d < 8; ++d) c[d] = _mm256_i32gather_ps(data, _mm256_add_epi32(base, tap[d]), 4);
    const __m256 c00 = lerp8(fx, c[0], c[1]), c10 = lerp8(fx, c[2], c[3]);
    const __m256 c01 = lerp8(fx, c[4], c[5]), c11 = lerp8(fx, c[6], c[7]);
    const __m256 c0 = lerp8(fy, c00, c10), c1 = lerp8(fy, c01, c11);
    const __m256 value = lerp8(fz, c0, c1);
    const __m256 nan_position =
        _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(x, x, _CMP_UNORD_Q), _mm256_cmp_ps(y, y, _CMP_UNORD_Q)),
                     _mm256_cmp_ps(z, z, _CMP_UNORD_Q));
    const __m256 outside = _mm256_blendv_ps(bg, nan, nan_position);
    _mm256_storeu_ps(out + p, _mm256_blendv_ps(outside, value, inside));
  }
  return p;
}

}  // namespace

size_t sample_linear_scalar_dense_avx2(const GridData& g, const float* x, const float* y, const float* z, size_t n,
                                       float* out) {
  // 32-bit gather offsets: grids of fewer than 2^31 cells (8 GiB of floats).
  if (!cpu_has_avx2() || g.domain().cell_count() >= (int64_t(1) << 31)) return 0;
  return sample_avx2(g, x, y, z, n, out);
}

}  // namespace felt
