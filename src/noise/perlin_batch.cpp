// Perlin noise and its gradient over a batch of points, eight lanes at a time where the
// CPU has AVX2.
//
// Each lane performs exactly the operations of perlin_noise() in the same order (no FMA:
// the build never contracts), so the bits are the scalar kernel's; the lanes differ only
// in how the tables are read (gathers of permutation pairs, permutes of the gradient
// table). A batch's last few values pad a vector of eight; its gradients, and machines
// without AVX2, take the scalar kernel.
#include <immintrin.h>

#include <algorithm>
#include <cfloat>

#include "noise/perlin.h"
#include "util/avx2_lanes.h"
#include "util/cpu.h"

namespace felt {

namespace {

// The scalar kernel's gradient table (perlin.cpp's kGradients) by component, read with
// in-register permutes instead of gathers: at sixteen lanes one permute of the whole
// table, at eight one of each half (hashes 0-7 and 8-15) and a blend.
constexpr float kGradientX[16] = {1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0, 1, 0, -1, 0};
constexpr float kGradientY[16] = {1, 1, -1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1};
constexpr float kGradientZ[16] = {0, 0, 0, 0, 1, 1, -1, -1, 1, 1, -1, -1, 0, 1, 0, -1};

__attribute__((target("avx2"))) inline __m256 fade8(__m256 t) {
  // t * t * t * (t * (t * 6 - 15) + 10), left to right as C++ evaluates it.
  const __m256 inner = _mm256_add_ps(
      _mm256_mul_ps(t, _mm256_sub_ps(_mm256_mul_ps(t, _mm256_set1_ps(6)), _mm256_set1_ps(15))), _mm256_set1_ps(10));
  return _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(t, t), t), inner);
}

__attribute__((target("avx2"))) inline __m256 lerp8(__m256 t, __m256 a, __m256 b) {
  return _mm256_add_ps(a, _mm256_mul_ps(t, _mm256_sub_ps(b, a)));
}

// One component of the gradient the hash selects.
__attribute__((target("avx2"))) inline __m256 gradient8(const float (&table)[16], __m256i hash) {
  const __m256 low = _mm256_permutevar8x32_ps(_mm256_loadu_ps(table), hash);  // uses hash & 7
  const __m256 high = _mm256_permutevar8x32_ps(_mm256_loadu_ps(table + 8), hash);
  const __m256 upper = _mm256_castsi256_ps(_mm256_slli_epi32(hash, 28));  // bit 3 as the sign bit
  return _mm256_blendv_ps(low, high, upper);
}

// g[0] * x + g[1] * y + g[2] * z for the gradient the hash selects, as the scalar kernel
// sums it.
__attribute__((target("avx2"))) inline __m256 grad_dot8(__m256i hash, __m256 x, __m256 y, __m256 z) {
  const __m256 gx = gradient8(kGradientX, hash), gy = gradient8(kGradientY, hash), gz = gradient8(kGradientZ, hash);
  return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(gx, x), _mm256_mul_ps(gy, y)), _mm256_mul_ps(gz, z));
}

// locate(): the lattice cell mod 256 (the clamp keeps the conversion defined; it is
// exact, the floors being whole numbers within int's range).
__attribute__((target("avx2"))) inline __m256i wrap8(__m256 f) {
  const __m256 clamped = _mm256_min_ps(_mm256_max_ps(f, _mm256_set1_ps(-2.0e9f)), _mm256_set1_ps(2.0e9f));
  return _mm256_and_si256(_mm256_cvttps_epi32(clamped), _mm256_set1_epi32(255));
}

__attribute__((target("avx2"))) inline __m256i at8(const int32_t* p, __m256i k) {
  return _mm256_i32gather_epi32(p, k, 4);
}
__attribute__((target("avx2"))) inline __m256i low16(__m256i pair) {
  return _mm256_and_si256(pair, _mm256_set1_epi32(0xffff));
}
__attribute__((target("avx2"))) inline __m256i high16(__m256i pair) { return _mm256_srli_epi32(pair, 16); }

__attribute__((target("avx2"))) size_t perlin_avx2(const int32_t* p, const float* xs, const float* ys, const float* zs,
                                                   size_t n, float* out) {
  const __m256 one = _mm256_set1_ps(1);
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    __m256 x = _mm256_loadu_ps(xs + i), y = _mm256_loadu_ps(ys + i), z = _mm256_loadu_ps(zs + i);
    // The scalar kernel returns 0 where a coordinate is not finite; such lanes compute
    // on 0 here and are zeroed at the end.
    const __m256 finite = within8(x, y, z, FLT_MAX);
    x = _mm256_and_ps(x, finite);
    y = _mm256_and_ps(y, finite);
    z = _mm256_and_ps(z, finite);
    const __m256 flx = _mm256_floor_ps(x), fly = _mm256_floor_ps(y), flz = _mm256_floor_ps(z);
    const __m256i X = wrap8(flx), Y = wrap8(fly), Z = wrap8(flz);
    x = _mm256_sub_ps(x, flx);
    y = _mm256_sub_ps(y, fly);
    z = _mm256_sub_ps(z, flz);
    const __m256 u = fade8(x), v = fade8(y), w = fade8(z);
    // Each gather reads perm[k] and perm[k + 1] at once (perlin_pairs): seven, not 14.
    const __m256i PX = at8(p, X);
    const __m256i A = _mm256_add_epi32(low16(PX), Y), B = _mm256_add_epi32(high16(PX), Y);
    const __m256i PA = at8(p, A), PB = at8(p, B);
    const __m256i AA = _mm256_add_epi32(low16(PA), Z), AB = _mm256_add_epi32(high16(PA), Z);
    const __m256i BA = _mm256_add_epi32(low16(PB), Z), BB = _mm256_add_epi32(high16(PB), Z);
    const __m256i HAA = at8(p, AA), HBA = at8(p, BA), HAB = at8(p, AB), HBB = at8(p, BB);
    const __m256 x1 = _mm256_sub_ps(x, one), y1 = _mm256_sub_ps(y, one), z1 = _mm256_sub_ps(z, one);
    const __m256 near = lerp8(v, lerp8(u, grad_dot8(low16(HAA), x, y, z), grad_dot8(low16(HBA), x1, y, z)),
                              lerp8(u, grad_dot8(low16(HAB), x, y1, z), grad_dot8(low16(HBB), x1, y1, z)));
    const __m256 far = lerp8(v, lerp8(u, grad_dot8(high16(HAA), x, y, z1), grad_dot8(high16(HBA), x1, y, z1)),
                             lerp8(u, grad_dot8(high16(HAB), x, y1, z1), grad_dot8(high16(HBB), x1, y1, z1)));
    _mm256_storeu_ps(out + i, _mm256_and_ps(lerp8(w, near, far), finite));
  }
  return i;
}

// The same kernel sixteen lanes at a time where the CPU has AVX-512F.
// (The masked forms with every lane set throughout: GCC 12 warns that the plain ones'
// undefined source may be used uninitialized.)
constexpr __mmask16 kAll = 0xffff;

__attribute__((target("avx512f"))) inline __m512 fade16(__m512 t) {
  const __m512 inner = _mm512_add_ps(
      _mm512_mul_ps(t, _mm512_sub_ps(_mm512_mul_ps(t, _mm512_set1_ps(6)), _mm512_set1_ps(15))), _mm512_set1_ps(10));
  return _mm512_mul_ps(_mm512_mul_ps(_mm512_mul_ps(t, t), t), inner);
}

__attribute__((target("avx512f"))) inline __m512 lerp16(__m512 t, __m512 a, __m512 b) {
  return _mm512_add_ps(a, _mm512_mul_ps(t, _mm512_sub_ps(b, a)));
}

__attribute__((target("avx512f"))) inline __m512 grad_dot16(__m512i hash, __m512 x, __m512 y, __m512 z) {
  const __m512 gx = _mm512_maskz_permutexvar_ps(kAll, hash, _mm512_loadu_ps(kGradientX));
  const __m512 gy = _mm512_maskz_permutexvar_ps(kAll, hash, _mm512_loadu_ps(kGradientY));
  const __m512 gz = _mm512_maskz_permutexvar_ps(kAll, hash, _mm512_loadu_ps(kGradientZ));
  return _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(gx, x), _mm512_mul_ps(gy, y)), _mm512_mul_ps(gz, z));
}

__attribute__((target("avx512f"))) inline __m512i wrap16(__m512 f) {
  const __m512 clamped =
      _mm512_maskz_min_ps(kAll, _mm512_maskz_max_ps(kAll, f, _mm512_set1_ps(-2.0e9f)), _mm512_set1_ps(2.0e9f));
  return _mm512_and_epi32(_mm512_maskz_cvttps_epi32(kAll, clamped), _mm512_set1_epi32(255));
}

__attribute__((target("avx512f"))) inline __m512 floor16(__m512 x) {
  return _mm512_maskz_roundscale_ps(kAll, x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
}

__attribute__((target("avx512f"))) inline __m512i at16(const int32_t* p, __m512i k) {
  return _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), kAll, k, p, 4);
}
__attribute__((target("avx512f"))) inline __m512i low16x(__m512i pair) {
  return _mm512_and_epi32(pair, _mm512_set1_epi32(0xffff));
}
__attribute__((target("avx512f"))) inline __m512i high16x(__m512i pair) {
  return _mm512_maskz_srli_epi32(kAll, pair, 16);
}

__attribute__((target("avx512f"))) size_t perlin_avx512(const int32_t* p, const float* xs, const float* ys,
                                                        const float* zs, size_t n, float* out) {
  const __m512 largest = _mm512_set1_ps(FLT_MAX), one = _mm512_set1_ps(1);
  size_t i = 0;
  for (; i + 16 <= n; i += 16) {
    __m512 x = _mm512_loadu_ps(xs + i), y = _mm512_loadu_ps(ys + i), z = _mm512_loadu_ps(zs + i);
    const __mmask16 finite = _mm512_cmp_ps_mask(_mm512_abs_ps(x), largest, _CMP_LE_OQ) &
                             _mm512_cmp_ps_mask(_mm512_abs_ps(y), largest, _CMP_LE_OQ) &
                             _mm512_cmp_ps_mask(_mm512_abs_ps(z), largest, _CMP_LE_OQ);
    x = _mm512_maskz_mov_ps(finite, x);
    y = _mm512_maskz_mov_ps(finite, y);
    z = _mm512_maskz_mov_ps(finite, z);
    const __m512 flx = floor16(x), fly = floor16(y), flz = floor16(z);
    const __m512i X = wrap16(flx), Y = wrap16(fly), Z = wrap16(flz);
    x = _mm512_sub_ps(x, flx);
    y = _mm512_sub_ps(y, fly);
    z = _mm512_sub_ps(z, flz);
    const __m512 u = fade16(x), v = fade16(y), w = fade16(z);
    const __m512i PX = at16(p, X);
    const __m512i A = _mm512_add_epi32(low16x(PX), Y), B = _mm512_add_epi32(high16x(PX), Y);
    const __m512i PA = at16(p, A), PB = at16(p, B);
    const __m512i AA = _mm512_add_epi32(low16x(PA), Z), AB = _mm512_add_epi32(high16x(PA), Z);
    const __m512i BA = _mm512_add_epi32(low16x(PB), Z), BB = _mm512_add_epi32(high16x(PB), Z);
    const __m512i HAA = at16(p, AA), HBA = at16(p, BA), HAB = at16(p, AB), HBB = at16(p, BB);
    const __m512 x1 = _mm512_sub_ps(x, one), y1 = _mm512_sub_ps(y, one), z1 = _mm512_sub_ps(z, one);
    const __m512 near = lerp16(v, lerp16(u, grad_dot16(low16x(HAA), x, y, z), grad_dot16(low16x(HBA), x1, y, z)),
                               lerp16(u, grad_dot16(low16x(HAB), x, y1, z), grad_dot16(low16x(HBB), x1, y1, z)));
    const __m512 far = lerp16(v, lerp16(u, grad_dot16(high16x(HAA), x, y, z1), grad_dot16(high16x(HBA), x1, y, z1)),
                              lerp16(u, grad_dot16(high16x(HAB), x, y1, z1), grad_dot16(high16x(HBB), x1, y1, z1)));
    _mm512_storeu_ps(out + i, _mm512_maskz_mov_ps(finite, lerp16(w, near, far)));
  }
  return i;
}

__attribute__((target("avx2"))) inline __m256 dfade8(__m256 t) {
  // 30 * t * t * (t * (t - 2) + 1), left to right.
  const __m256 inner = _mm256_add_ps(_mm256_mul_ps(t, _mm256_sub_ps(t, _mm256_set1_ps(2))), _mm256_set1_ps(1));
  return _mm256_mul_ps(_mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(30), t), t), inner);
}

// The gradient of perlin_noise (perlin_derivatives at order 1), eight lanes at a time:
// per corner, in the scalar kernel's order, W = prod (b ? s : 1 - s), g = G . (f - b),
// and gr_a += dW_a W_b1 W_b2 g + W G_a.
__attribute__((target("avx2"))) size_t perlin_gradient_avx2(const int32_t* p, const float* xs, const float* ys,
                                                            const float* zs, size_t n, float* gx_out, float* gy_out,
                                                            float* gz_out) {
  const __m256 one = _mm256_set1_ps(1);
  const __m256 sign = _mm256_castsi256_ps(_mm256_set1_epi32(int(0x80000000u)));
  size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    __m256 f[3] = {_mm256_loadu_ps(xs + i), _mm256_loadu_ps(ys + i), _mm256_loadu_ps(zs + i)};
    const __m256 finite = within8(f[0], f[1], f[2], FLT_MAX);
    __m256i cell[3];
    __m256 s[3], ds[3];
    for (int a = 0; a < 3; ++a) {
      f[a] = _mm256_and_ps(f[a], finite);
      const __m256 fl = _mm256_floor_ps(f[a]);
      cell[a] = wrap8(fl);
      f[a] = _mm256_sub_ps(f[a], fl);
      s[a] = fade8(f[a]);
      ds[a] = dfade8(f[a]);
    }
    const __m256i PX = at8(p, cell[0]);
    const __m256i A = _mm256_add_epi32(low16(PX), cell[1]), B = _mm256_add_epi32(high16(PX), cell[1]);
    const __m256i PA = at8(p, A), PB = at8(p, B);
    const __m256i AA = _mm256_add_epi32(low16(PA), cell[2]), AB = _mm256_add_epi32(high16(PA), cell[2]);
    const __m256i BA = _mm256_add_epi32(low16(PB), cell[2]), BB = _mm256_add_epi32(high16(PB), cell[2]);
    const __m256i HAA = at8(p, AA), HBA = at8(p, BA), HAB = at8(p, AB), HBB = at8(p, BB);
    // Corner hashes by bits (bx | by << 1 | bz << 2), as perlin_derivatives orders them.
    const __m256i hashes[8] = {low16(HAA),  low16(HBA),  low16(HAB),  low16(HBB),
                               high16(HAA), high16(HBA), high16(HAB), high16(HBB)};
    __m256 gr[3] = {_mm256_setzero_ps(), _mm256_setzero_ps(), _mm256_setzero_ps()};
    for (int corner = 0; corner < 8; ++corner) {
      const __m256 G[3] = {gradient8(kGradientX, hashes[corner]), gradient8(kGradientY, hashes[corner]),
                           gradient8(kGradientZ, hashes[corner])};
      __m256 W[3], dW[3], rel[3];
      for (int a = 0; a < 3; ++a) {
        const bool b = (corner >> a) & 1;
        W[a] = b ? s[a] : _mm256_sub_ps(one, s[a]);
        dW[a] = b ? ds[a] : _mm256_xor_ps(ds[a], sign);  // -ds, exactly
        rel[a] = _mm256_sub_ps(f[a], b ? one : _mm256_setzero_ps());
      }
      const __m256 g = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(G[0], rel[0]), _mm256_mul_ps(G[1], rel[1])),
                                     _mm256_mul_ps(G[2], rel[2]));
      const __m256 w = _mm256_mul_ps(_mm256_mul_ps(W[0], W[1]), W[2]);
      for (int a = 0; a < 3; ++a) {
        const __m256 others = _mm256_mul_ps(W[(a + 1) % 3], W[(a + 2) % 3]);
        gr[a] =
            _mm256_add_ps(gr[a], _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(dW[a], others), g), _mm256_mul_ps(w, G[a])));
      }
    }
    _mm256_storeu_ps(gx_out + i, _mm256_and_ps(gr[0], finite));
    _mm256_storeu_ps(gy_out + i, _mm256_and_ps(gr[1], finite));
    _mm256_storeu_ps(gz_out + i, _mm256_and_ps(gr[2], finite));
  }
  return i;
}

}  // namespace

std::array<int32_t, 512> perlin_pairs(const std::array<uint8_t, 512>& perm) {
  std::array<int32_t, 512> pairs{};
  for (size_t k = 0; k < 512; ++k) pairs[k] = int32_t(perm[k]) | int32_t(perm[(k + 1) % 512]) << 16;
  return pairs;
}

void perlin_noise_batch(const std::array<uint8_t, 512>& perm, const std::array<int32_t, 512>& pairs, const float* x,
                        const float* y, const float* z, size_t n, float* out) {
  if (!cpu_has_avx2()) {
    for (size_t i = 0; i < n; ++i) out[i] = perlin_noise(perm, x[i], y[i], z[i]);
    return;
  }
  size_t done = cpu_has_avx512f() ? perlin_avx512(pairs.data(), x, y, z, n, out) : 0;
  done += perlin_avx2(pairs.data(), x + done, y + done, z + done, n - done, out + done);
  if (done == n) return;
  // The last few points through the same kernel, padded to eight lanes (each lane's bits
  // are its own): the scalar kernel costs 3.4x per point (N1), and most batches end so.
  float px[8] = {}, py[8] = {}, pz[8] = {}, po[8];
  std::copy(x + done, x + n, px), std::copy(y + done, y + n, py), std::copy(z + done, z + n, pz);
  perlin_avx2(pairs.data(), px, py, pz, 8, po);
  std::copy(po, po + (n - done), out + done);
}

void perlin_gradient_batch(const std::array<uint8_t, 512>& perm, const std::array<int32_t, 512>& pairs, const float* x,
                           const float* y, const float* z, size_t n, float* gx, float* gy, float* gz) {
  const size_t done = cpu_has_avx2() ? perlin_gradient_avx2(pairs.data(), x, y, z, n, gx, gy, gz) : 0;
  float tmp[4];
  for (size_t i = done; i < n; ++i) {
    perlin_derivatives(perm, x[i], y[i], z[i], 1, tmp);
    gx[i] = tmp[1], gy[i] = tmp[2], gz[i] = tmp[3];
  }
}

}  // namespace felt
