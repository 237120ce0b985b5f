// cacheread's hot paths at eight lanes where the CPU has AVX2 (grid/sampler_avx2.h):
// trilinear values of a dense scalar grid, trilinear values with their gradient, and
// Catmull-Rom values (a background or a periodic outside).
//
// Each lane performs exactly the operations of the scalar loops in grid/sampler.cpp, in
// their order (no FMA: the build never contracts): the affine index map, std::clamp as
// two blends (max/min instructions differ from it at -0), truncation, the axes' weights,
// the taps' sums. The taps are gathered; lanes outside the cells gather from a position
// made 0 and are then replaced by what the scalar loop puts there (the background, 0
// for a gradient, or NaN at a NaN position).
#include "grid/sampler_avx2.h"

#include <immintrin.h>

#include <cfloat>
#include <cmath>
#include <cstdint>

#include "util/avx2_lanes.h"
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

// What the scalar loops put outside the cells: NaN at a NaN position, else `fill`.
__attribute__((target("avx2"))) inline __m256 outside8(__m256 x, __m256 y, __m256 z, __m256 fill) {
  const __m256 nan_position =
      _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(x, x, _CMP_UNORD_Q), _mm256_cmp_ps(y, y, _CMP_UNORD_Q)),
                   _mm256_cmp_ps(z, z, _CMP_UNORD_Q));
  return _mm256_blendv_ps(fill, _mm256_set1_ps(NAN), nan_position);
}

// Inside the range test of sample_points: -0.5 <= u <= n - 0.5 on every axis (NaN fails).
__attribute__((target("avx2"))) inline __m256 in_cells8(__m256 q, int64_t cells) {
  return _mm256_and_ps(_mm256_cmp_ps(q, _mm256_set1_ps(-0.5f), _CMP_GE_OQ),
                       _mm256_cmp_ps(q, _mm256_set1_ps(float(cells) - 0.5f), _CMP_LE_OQ));
}
__attribute__((target("avx2"))) inline __m256 in_cells8(__m256 u, __m256 v, __m256 w, const int64_t* n) {
  return _mm256_and_ps(_mm256_and_ps(in_cells8(u, n[0]), in_cells8(v, n[1])), in_cells8(w, n[2]));
}

// linear_axis for n >= 2: taps i0, i0 + 1; weights 1 - f, f; their slopes -1, 1 where
// u lies between the outermost centres, else 0.
struct LinearAxis8 {
  __m256i i0;
  __m256 w[2], dw[2];
};
__attribute__((target("avx2"))) inline LinearAxis8 linear_axis8(__m256 u, int64_t n) {
  const __m256 last = _mm256_set1_ps(float(n - 1)), zero = _mm256_setzero_ps();
  const __m256 interior = _mm256_and_ps(_mm256_cmp_ps(u, zero, _CMP_GE_OQ), _mm256_cmp_ps(u, last, _CMP_LE_OQ));
  const __m256 c = clamp8(u, zero, last);
  LinearAxis8 a;
  a.i0 = _mm256_min_epi32(_mm256_cvttps_epi32(c), _mm256_set1_epi32(int32_t(n - 2)));
  const __m256 f = _mm256_sub_ps(c, _mm256_cvtepi32_ps(a.i0));
  a.w[0] = _mm256_sub_ps(_mm256_set1_ps(1.0f), f);
  a.w[1] = f;
  a.dw[0] = _mm256_and_ps(_mm256_set1_ps(-1.0f), interior);
  a.dw[1] = _mm256_and_ps(_mm256_set1_ps(1.0f), interior);
  return a;
}

// cubic_axis (n >= 4) or periodic_axis (n >= 4): four taps and their Catmull-Rom weights.
struct CubicAxis8 {
  __m256i idx[4];
  __m256 w[4];
};
__attribute__((target("avx2"))) inline void catmull_rom8(__m256 t, CubicAxis8& a) {
  const __m256 half = _mm256_set1_ps(0.5f), t2 = _mm256_mul_ps(t, t), t3 = _mm256_mul_ps(t2, t);
  const __m256 sign = _mm256_set1_ps(-0.0f), two = _mm256_set1_ps(2), three = _mm256_set1_ps(3),
               four = _mm256_set1_ps(4), five = _mm256_set1_ps(5), minus_three = _mm256_set1_ps(-3);
  // 0.5 (-t3 + 2 t2 - t), 0.5 (3 t3 - 5 t2 + 2), 0.5 (-3 t3 + 4 t2 + t), 0.5 (t3 - t2)
  a.w[0] = _mm256_mul_ps(half, _mm256_sub_ps(_mm256_add_ps(_mm256_xor_ps(t3, sign), _mm256_mul_ps(two, t2)), t));
  a.w[1] = _mm256_mul_ps(half, _mm256_add_ps(_mm256_sub_ps(_mm256_mul_ps(three, t3), _mm256_mul_ps(five, t2)), two));
  a.w[2] =
      _mm256_mul_ps(half, _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(minus_three, t3), _mm256_mul_ps(four, t2)), t));
  a.w[3] = _mm256_mul_ps(half, _mm256_sub_ps(t3, t2));
}
__attribute__((target("avx2"))) inline CubicAxis8 cubic_axis8(__m256 u, int64_t n) {
  const __m256 c = clamp8(u, _mm256_setzero_ps(), _mm256_set1_ps(float(n - 1)));
  const __m256i i0 = _mm256_min_epi32(_mm256_cvttps_epi32(c), _mm256_set1_epi32(int32_t(n - 2)));
  CubicAxis8 a;
  const __m256i top = _mm256_set1_epi32(int32_t(n - 1));
  for (int k = 0; k < 4; ++k)
    a.idx[k] =
        _mm256_min_epi32(_mm256_max_epi32(_mm256_add_epi32(i0, _mm256_set1_epi32(k - 1)), _mm256_setzero_si256()), top);
  catmull_rom8(_mm256_sub_ps(c, _mm256_cvtepi32_ps(i0)), a);
  return a;
}
__attribute__((target("avx2"))) inline CubicAxis8 periodic_axis8(__m256 u, int64_t n) {
  // wrap_base: m0 = u - n floor(u / n), 0 where rounding leaves [0, n); i0 = min(m, n - 1).
  const __m256 fn = _mm256_set1_ps(float(n));
  const __m256 m0 = _mm256_sub_ps(
      u, _mm256_mul_ps(fn, _mm256_round_ps(_mm256_div_ps(u, fn), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)));
  const __m256 m = _mm256_and_ps(
      m0, _mm256_and_ps(_mm256_cmp_ps(m0, _mm256_setzero_ps(), _CMP_GE_OQ), _mm256_cmp_ps(m0, fn, _CMP_LT_OQ)));
  const __m256i i0 = _mm256_min_epi32(_mm256_cvttps_epi32(m), _mm256_set1_epi32(int32_t(n - 1)));
  CubicAxis8 a;
  // ((i0 - 1 + k) % n + n) % n for i0 - 1 + k in [-1, n + 1] and n >= 4: one wrap.
  const __m256i vn = _mm256_set1_epi32(int32_t(n)), below = _mm256_set1_epi32(-1);
  for (int k = 0; k < 4; ++k) {
    const __m256i q = _mm256_add_epi32(i0, _mm256_set1_epi32(k - 1));
    const __m256i up = _mm256_and_si256(_mm256_cmpgt_epi32(_mm256_setzero_si256(), q), vn);
    const __m256i down = _mm256_and_si256(_mm256_cmpgt_epi32(q, _mm256_add_epi32(vn, below)), vn);
    a.idx[k] = _mm256_sub_epi32(_mm256_add_epi32(q, up), down);
  }
  catmull_rom8(_mm256_sub_ps(m, _mm256_cvtepi32_ps(i0)), a);
  return a;
}

// interpolate<2, 1> with order 1: the value and the world gradient.
__attribute__((target("avx2"))) size_t gradient_avx2(const GridData& g, const float* xs, const float* ys,
                                                     const float* zs, size_t n, float* const* out) {
  const Domain::Affine& t = g.world_to_index();
  const int64_t cells[3] = {g.nx(), g.ny(), g.nz()};
  const __m256i vnx = _mm256_set1_epi32(int32_t(cells[0])), vny = _mm256_set1_epi32(int32_t(cells[1]));
  const __m256 bg = _mm256_set1_ps(g.background()), zero = _mm256_setzero_ps();
  const float* data = g.data();
  size_t p = 0;
  for (; p + 8 <= n; p += 8) {
    const __m256 x = _mm256_loadu_ps(xs + p), y = _mm256_loadu_ps(ys + p), z = _mm256_loadu_ps(zs + p);
    __m256 u = index8(t, 0, x, y, z), v = index8(t, 1, x, y, z), w = index8(t, 2, x, y, z);
    const __m256 inside = in_cells8(u, v, w, cells);
    u = _mm256_and_ps(u, inside), v = _mm256_and_ps(v, inside), w = _mm256_and_ps(w, inside);
    const LinearAxis8 ax = linear_axis8(u, cells[0]), ay = linear_axis8(v, cells[1]), az = linear_axis8(w, cells[2]);
    __m256 val = zero, du = zero, dv = zero, dw = zero;
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j) {
        const __m256 wjk = _mm256_mul_ps(ay.w[j], az.w[k]);
        const __m256i row =
            _mm256_mullo_epi32(_mm256_add_epi32(_mm256_mullo_epi32(_mm256_add_epi32(az.i0, _mm256_set1_epi32(k)), vny),
                                                _mm256_add_epi32(ay.i0, _mm256_set1_epi32(j))),
                               vnx);
        for (int i = 0; i < 2; ++i) {
          const __m256 cell =
              _mm256_i32gather_ps(data, _mm256_add_epi32(row, _mm256_add_epi32(ax.i0, _mm256_set1_epi32(i))), 4);
          val = _mm256_add_ps(val, _mm256_mul_ps(_mm256_mul_ps(ax.w[i], wjk), cell));
          du = _mm256_add_ps(du, _mm256_mul_ps(_mm256_mul_ps(ax.dw[i], wjk), cell));
          dv = _mm256_add_ps(dv, _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(ax.w[i], ay.dw[j]), az.w[k]), cell));
          dw = _mm256_add_ps(dw, _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(ax.w[i], ay.w[j]), az.dw[k]), cell));
        }
      }
    _mm256_storeu_ps(out[0] + p, _mm256_blendv_ps(outside8(x, y, z, bg), val, inside));
    const __m256 flat = outside8(x, y, z, zero);
    for (int i = 0; i < 3; ++i) {
      const __m256 d = _mm256_add_ps(
          _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(t.a.m[0][i]), du), _mm256_mul_ps(_mm256_set1_ps(t.a.m[1][i]), dv)),
          _mm256_mul_ps(_mm256_set1_ps(t.a.m[2][i]), dw));
      _mm256_storeu_ps(out[1 + i] + p, _mm256_blendv_ps(flat, d, inside));
    }
  }
  return p;
}

// interpolate<4, 1> with order 0, its 64 taps summed in the scalar loop's order.
__attribute__((target("avx2"))) size_t cubic_avx2(const GridData& g, const float* xs, const float* ys, const float* zs,
                                                  size_t n, float* out) {
  const Domain::Affine& t = g.world_to_index();
  const int64_t cells[3] = {g.nx(), g.ny(), g.nz()};
  const bool periodic = g.periodic();
  const __m256i vnx = _mm256_set1_epi32(int32_t(cells[0])), vny = _mm256_set1_epi32(int32_t(cells[1]));
  const __m256 bg = _mm256_set1_ps(g.background());
  const float* data = g.data();
  size_t p = 0;
  for (; p + 8 <= n; p += 8) {
    const __m256 x = _mm256_loadu_ps(xs + p), y = _mm256_loadu_ps(ys + p), z = _mm256_loadu_ps(zs + p);
    __m256 u = index8(t, 0, x, y, z), v = index8(t, 1, x, y, z), w = index8(t, 2, x, y, z);
    const __m256 inside = periodic ? within8(u, v, w, FLT_MAX) : in_cells8(u, v, w, cells);  // periodic: finite
    u = _mm256_and_ps(u, inside), v = _mm256_and_ps(v, inside), w = _mm256_and_ps(w, inside);
    const CubicAxis8 ax = periodic ? periodic_axis8(u, cells[0]) : cubic_axis8(u, cells[0]);
    const CubicAxis8 ay = periodic ? periodic_axis8(v, cells[1]) : cubic_axis8(v, cells[1]);
    const CubicAxis8 az = periodic ? periodic_axis8(w, cells[2]) : cubic_axis8(w, cells[2]);
    __m256 val = _mm256_setzero_ps();
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j) {
        const __m256 wjk = _mm256_mul_ps(ay.w[j], az.w[k]);
        const __m256i row = _mm256_mullo_epi32(_mm256_add_epi32(_mm256_mullo_epi32(az.idx[k], vny), ay.idx[j]), vnx);
        for (int i = 0; i < 4; ++i) {
          const __m256 cell = _mm256_i32gather_ps(data, _mm256_add_epi32(row, ax.idx[i]), 4);
          val = _mm256_add_ps(val, _mm256_mul_ps(_mm256_mul_ps(ax.w[i], wjk), cell));
        }
      }
    _mm256_storeu_ps(out + p, _mm256_blendv_ps(outside8(x, y, z, bg), val, inside));
  }
  return p;
}

// 32-bit gather offsets: grids of fewer than 2^31 cells (8 GiB of floats).
bool gathers(const GridData& g) { return cpu_has_avx2() && g.domain().cell_count() < (int64_t(1) << 31); }

}  // namespace

size_t sample_linear_gradient_scalar_dense_avx2(const GridData& g, const float* x, const float* y, const float* z,
                                                size_t n, float* const* out) {
  if (!gathers(g) || g.nx() < 2 || g.ny() < 2 || g.nz() < 2) return 0;
  return gradient_avx2(g, x, y, z, n, out);
}

size_t sample_cubic_scalar_dense_avx2(const GridData& g, const float* x, const float* y, const float* z, size_t n,
                                      float* out) {
  if (!gathers(g) || g.nx() < 4 || g.ny() < 4 || g.nz() < 4) return 0;
  return cubic_avx2(g, x, y, z, n, out);
}

size_t sample_linear_scalar_dense_avx2(const GridData& g, const float* x, const float* y, const float* z, size_t n,
                                       float* out) {
  if (!gathers(g)) return 0;
  return sample_avx2(g, x, y, z, n, out);
}

}  // namespace felt
