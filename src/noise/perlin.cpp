// Improved Perlin noise: the reference algorithm, extended with exact derivatives.
#include "noise/perlin.h"

#include <algorithm>
#include <cmath>

namespace felt {

namespace {

constexpr uint8_t kReference[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103, 30,  69,  142,
    8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203,
    117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175, 74,  165,
    71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,
    55,  46,  245, 40,  244, 102, 143, 54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,
    18,  169, 200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250,
    124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,  182, 189,
    28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104, 218, 246, 97,  228, 251, 34,
    242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,
    181, 199, 106, 157, 184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114,
    67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180};

inline float fade(float t) { return t * t * t * (t * (t * 6 - 15) + 10); }
inline float dfade(float t) { return 30 * t * t * (t * (t - 2) + 1); }
inline float ddfade(float t) { return 60 * t * (t * (2 * t - 3) + 1); }
inline float lerp(float t, float a, float b) { return a + t * (b - a); }

// Perlin's gradient selection: the 12 cube-edge directions (4 of them repeated), as a
// table. The reference computes (+-u) + (+-v) with u, v two of x, y, z; the table's dot
// product adds the same two terms and exact zeros, so it rounds identically, without
// the reference's data-dependent branches.
constexpr float kGradients[16][3] = {{1, 1, 0},  {-1, 1, 0},  {1, -1, 0}, {-1, -1, 0}, {1, 0, 1},  {-1, 0, 1},
                                     {1, 0, -1}, {-1, 0, -1}, {0, 1, 1},  {0, -1, 1},  {0, 1, -1}, {0, -1, -1},
                                     {1, 1, 0},  {0, -1, 1},  {-1, 1, 0}, {0, -1, -1}};

inline float grad_dot(int hash, float x, float y, float z) {
  const float* g = kGradients[hash & 15];
  return g[0] * x + g[1] * y + g[2] * z;
}

inline void grad_vector(int hash, float g[3]) {
  const float* t = kGradients[hash & 15];
  g[0] = t[0];
  g[1] = t[1];
  g[2] = t[2];
}

struct Cell {
  int X, Y, Z;
  float fx, fy, fz;
};

inline Cell locate(float x, float y, float z) {
  const float flx = std::floor(x), fly = std::floor(y), flz = std::floor(z);
  // Wrap in double-free integer arithmetic; the cast of a huge float is clamped to keep
  // it defined (such positions give the noise of some far lattice cell).
  auto wrap = [](float f) {
    const float c = f < -2.0e9f ? -2.0e9f : (f > 2.0e9f ? 2.0e9f : f);
    return int(static_cast<long long>(c) & 255);
  };
  return {wrap(flx), wrap(fly), wrap(flz), x - flx, y - fly, z - flz};
}

}  // namespace

const std::array<uint8_t, 512>& perlin_reference_permutation() {
  static const std::array<uint8_t, 512> p = [] {
    std::array<uint8_t, 512> a{};
    for (int i = 0; i < 512; ++i) a[size_t(i)] = kReference[i & 255];
    return a;
  }();
  return p;
}

float perlin_noise(const std::array<uint8_t, 512>& p, float x, float y, float z) {
  if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) return 0.0f;
  const Cell c = locate(x, y, z);
  x = c.fx;
  y = c.fy;
  z = c.fz;
  const float u = fade(x), v = fade(y), w = fade(z);
  const int A = p[size_t(c.X)] + c.Y, AA = p[size_t(A)] + c.Z, AB = p[size_t(A + 1)] + c.Z;
  const int B = p[size_t(c.X + 1)] + c.Y, BA = p[size_t(B)] + c.Z, BB = p[size_t(B + 1)] + c.Z;
  return lerp(
      w,
      lerp(v, lerp(u, grad_dot(p[size_t(AA)], x, y, z), grad_dot(p[size_t(BA)], x - 1, y, z)),
           lerp(u, grad_dot(p[size_t(AB)], x, y - 1, z), grad_dot(p[size_t(BB)], x - 1, y - 1, z))),
      lerp(v, lerp(u, grad_dot(p[size_t(AA + 1)], x, y, z - 1), grad_dot(p[size_t(BA + 1)], x - 1, y, z - 1)),
           lerp(u, grad_dot(p[size_t(AB + 1)], x, y - 1, z - 1), grad_dot(p[size_t(BB + 1)], x - 1, y - 1, z - 1))));
}

void perlin_noise(const std::array<uint8_t, 512>& p, float x, float y, float z, int order, float* out) {
  // The value comes from the reference evaluation order, so a tape that also needs
  // derivatives returns bit-for-bit the same value as a value-only tape.
  out[0] = perlin_noise(p, x, y, z);
  if (order > 0) perlin_derivatives(p, x, y, z, order, out);
}

void perlin_derivatives(const std::array<uint8_t, 512>& p, float x, float y, float z, int order, float* out) {
  const int n = order == 1 ? 4 : 10;
  if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) {
    for (int i = 1; i < n; ++i) out[i] = 0;
    return;
  }
  const Cell c = locate(x, y, z);
  const float f[3] = {c.fx, c.fy, c.fz};
  const int A = p[size_t(c.X)] + c.Y, AA = p[size_t(A)] + c.Z, AB = p[size_t(A + 1)] + c.Z;
  const int B = p[size_t(c.X + 1)] + c.Y, BA = p[size_t(B)] + c.Z, BB = p[size_t(B + 1)] + c.Z;
  // Corner hashes indexed by bits (bx | by << 1 | bz << 2), as the reference lerps them.
  const int hashes[8] = {p[size_t(AA)],     p[size_t(BA)],     p[size_t(AB)],     p[size_t(BB)],
                         p[size_t(AA + 1)], p[size_t(BA + 1)], p[size_t(AB + 1)], p[size_t(BB + 1)]};
  float s[3], ds[3], dds[3];
  for (int a = 0; a < 3; ++a) {
    s[a] = fade(f[a]);
    ds[a] = dfade(f[a]);
    dds[a] = ddfade(f[a]);
  }
  // noise = sum_c W(c) g_c with W = prod_a (b_a ? s_a : 1 - s_a) and g_c = G_c . (f - b).
  float gr[3] = {0, 0, 0};
  float h[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (int corner = 0; corner < 8; ++corner) {
    float G[3];
    grad_vector(hashes[corner], G);
    float W[3], dW[3], ddW[3], rel[3];
    for (int a = 0; a < 3; ++a) {
      const bool b = (corner >> a) & 1;
      W[a] = b ? s[a] : 1 - s[a];
      dW[a] = b ? ds[a] : -ds[a];
      ddW[a] = b ? dds[a] : -dds[a];
      rel[a] = f[a] - (b ? 1.0f : 0.0f);
    }
    const float g = G[0] * rel[0] + G[1] * rel[1] + G[2] * rel[2];
    const float w = W[0] * W[1] * W[2];
    for (int a = 0; a < 3; ++a) {
      const int b1 = (a + 1) % 3, b2 = (a + 2) % 3;
      const float others = W[b1] * W[b2];
      gr[a] += dW[a] * others * g + w * G[a];
      if (order >= 2) {
        h[a][a] += ddW[a] * others * g + 2 * dW[a] * others * G[a];
        for (int b = a + 1; b < 3; ++b) {
          const int o = 3 - a - b;  // the remaining axis
          h[a][b] += dW[a] * dW[b] * W[o] * g + dW[a] * W[b] * W[o] * G[b] + W[a] * dW[b] * W[o] * G[a];
        }
      }
    }
  }
  out[1] = gr[0];
  out[2] = gr[1];
  out[3] = gr[2];
  if (order >= 2) {
    out[4] = h[0][0];
    out[5] = h[0][1];
    out[6] = h[0][2];
    out[7] = h[1][1];
    out[8] = h[1][2];
    out[9] = h[2][2];
  }
}

namespace {

// Bounds of lerp(u, a, b) = a + u (b - a) for u in [ul, uh] (within [0, 1]), a in A,
// b in B: for fixed u it is a convex combination, so the extremes are at the ends of u.
inline void lerp_bounds(float ul, float uh, const float A[2], const float B[2], float out[2]) {
  out[0] = std::min((1 - ul) * A[0] + ul * B[0], (1 - uh) * A[0] + uh * B[0]);
  out[1] = std::max((1 - ul) * A[1] + ul * B[1], (1 - uh) * A[1] + uh * B[1]);
}

// Bounds of the gradient dot product g . (t - corner) for t in the sub-box [tl, th].
inline void dot_bounds(int hash, const float tl[3], const float th[3], const int corner[3], float out[2]) {
  const float* g = kGradients[hash & 15];
  out[0] = out[1] = 0;
  for (int a = 0; a < 3; ++a) {
    const float e0 = g[a] * (tl[a] - float(corner[a])), e1 = g[a] * (th[a] - float(corner[a]));
    out[0] += std::min(e0, e1);
    out[1] += std::max(e0, e1);
  }
}

}  // namespace

void perlin_bounds(const std::array<uint8_t, 512>& p, const float box_lo[3], const float box_hi[3], float& lo,
                   float& hi) {
  lo = -1.05f;
  hi = 1.05f;
  float first[3];
  int cells[3];
  for (int a = 0; a < 3; ++a) {
    if (!(std::fabs(box_lo[a]) < 1e6f && std::fabs(box_hi[a]) < 1e6f && box_lo[a] <= box_hi[a])) return;
    first[a] = std::floor(box_lo[a]);
    cells[a] = int(std::floor(box_hi[a]) - first[a]) + 1;
  }
  // In 64 bits: a box a million cells wide per axis overflowed the int product (the
  // random-graph fuzzer found the hang that made).
  if (int64_t(cells[0]) * cells[1] * cells[2] > 8) return;
  float blo = INFINITY, bhi = -INFINITY;
  for (int k = 0; k < cells[2]; ++k)
    for (int j = 0; j < cells[1]; ++j)
      for (int i = 0; i < cells[0]; ++i) {
        const float base[3] = {first[0] + float(i), first[1] + float(j), first[2] + float(k)};
        float tl[3], th[3], ul[3], uh[3];
        for (int a = 0; a < 3; ++a) {
          tl[a] = std::max(box_lo[a] - base[a], 0.0f);
          th[a] = std::min(box_hi[a] - base[a], 1.0f);
          ul[a] = fade(tl[a]);  // fade is increasing on [0, 1]
          uh[a] = fade(th[a]);
        }
        const Cell c = locate(base[0], base[1], base[2]);
        const int A = p[size_t(c.X)] + c.Y, AA = p[size_t(A)] + c.Z, AB = p[size_t(A + 1)] + c.Z;
        const int B = p[size_t(c.X + 1)] + c.Y, BA = p[size_t(B)] + c.Z, BB = p[size_t(B + 1)] + c.Z;
        const int hashes[8] = {p[size_t(AA)],     p[size_t(BA)],     p[size_t(AB)],     p[size_t(BB)],
                               p[size_t(AA + 1)], p[size_t(BA + 1)], p[size_t(AB + 1)], p[size_t(BB + 1)]};
        float d[8][2];
        for (int q = 0; q < 8; ++q) {
          const int corner[3] = {q & 1, (q >> 1) & 1, (q >> 2) & 1};
          dot_bounds(hashes[q], tl, th, corner, d[q]);
        }
        float x00[2], x10[2], x01[2], x11[2], y0[2], y1[2], r[2];
        lerp_bounds(ul[0], uh[0], d[0], d[1], x00);
        lerp_bounds(ul[0], uh[0], d[2], d[3], x10);
        lerp_bounds(ul[0], uh[0], d[4], d[5], x01);
        lerp_bounds(ul[0], uh[0], d[6], d[7], x11);
        lerp_bounds(ul[1], uh[1], x00, x10, y0);
        lerp_bounds(ul[1], uh[1], x01, x11, y1);
        lerp_bounds(ul[2], uh[2], y0, y1, r);
        blo = std::min(blo, r[0]);
        bhi = std::max(bhi, r[1]);
      }
  // The float evaluation rounds differently from these bounds by a few ulps of O(1)
  // values (and fade is increasing only up to rounding): 1e-5 covers both.
  lo = std::max(blo - 1e-5f, -1.05f);
  hi = std::min(bhi + 1e-5f, 1.05f);
}

}  // namespace felt
