// Trilinear and Catmull-Rom kernels over dense grids.
#include "grid/sampler.h"

#include <algorithm>
#include <cmath>

namespace felt {

namespace {

// One axis of a sample: the cells it reads and their weights (and weight derivatives).
template <int Taps>
struct Axis {
  int64_t idx[Taps];
  float w[Taps];
  float dw[Taps];  // d w / d u (index space)
};

// Index coordinate u in [-0.5, n - 0.5] (the caller checked) to taps.
inline void linear_axis(float u, int64_t n, Axis<2>& a) {
  if (n == 1) {
    a.idx[0] = a.idx[1] = 0;
    a.w[0] = 1; a.w[1] = 0;
    a.dw[0] = a.dw[1] = 0;
    return;
  }
  const float last = float(n - 1);
  const bool interior = u >= 0 && u <= last;
  const float c = std::clamp(u, 0.0f, last);
  int64_t i0 = std::min(int64_t(c), n - 2);
  const float f = c - float(i0);
  a.idx[0] = i0;
  a.idx[1] = i0 + 1;
  a.w[0] = 1 - f;
  a.w[1] = f;
  a.dw[0] = interior ? -1.0f : 0.0f;
  a.dw[1] = interior ? 1.0f : 0.0f;
}

inline void cubic_axis(float u, int64_t n, Axis<4>& a) {
  const float last = float(n - 1);
  const bool interior = n > 1 && u >= 0 && u <= last;
  const float c = std::clamp(u, 0.0f, last);
  const int64_t i0 = n > 1 ? std::min(int64_t(c), n - 2) : 0;
  const float t = c - float(i0);
  for (int k = 0; k < 4; ++k) a.idx[k] = std::clamp<int64_t>(i0 - 1 + k, 0, n - 1);
  const float t2 = t * t, t3 = t2 * t;
  a.w[0] = 0.5f * (-t3 + 2 * t2 - t);
  a.w[1] = 0.5f * (3 * t3 - 5 * t2 + 2);
  a.w[2] = 0.5f * (-3 * t3 + 4 * t2 + t);
  a.w[3] = 0.5f * (t3 - t2);
  const float s = interior ? 1.0f : 0.0f;
  a.dw[0] = s * 0.5f * (-3 * t2 + 4 * t - 1);
  a.dw[1] = s * 0.5f * (9 * t2 - 10 * t);
  a.dw[2] = s * 0.5f * (-9 * t2 + 8 * t + 1);
  a.dw[3] = s * 0.5f * (3 * t2 - 2 * t);
}

// Periodic axes: u (finite) is taken modulo n, so the taps wrap around and the
// interpolant (and its derivative) is continuous across the seam.
inline int64_t wrap_base(float u, int64_t n, float& t) {
  const float m0 = u - float(n) * std::floor(u / float(n));
  const float m = m0 >= 0 && m0 < float(n) ? m0 : 0.0f;  // rounding can land on n
  const int64_t i0 = std::min(int64_t(m), n - 1);
  t = m - float(i0);
  return i0;
}

inline void periodic_axis(float u, int64_t n, Axis<2>& a) {
  float f;
  const int64_t i0 = wrap_base(u, n, f);
  a.idx[0] = i0;
  a.idx[1] = (i0 + 1) % n;
  a.w[0] = 1 - f;
  a.w[1] = f;
  a.dw[0] = -1.0f;
  a.dw[1] = 1.0f;
}

inline void periodic_axis(float u, int64_t n, Axis<4>& a) {
  float t;
  const int64_t i0 = wrap_base(u, n, t);
  for (int k = 0; k < 4; ++k) a.idx[k] = ((i0 - 1 + k) % n + n) % n;
  const float t2 = t * t, t3 = t2 * t;
  a.w[0] = 0.5f * (-t3 + 2 * t2 - t);
  a.w[1] = 0.5f * (3 * t3 - 5 * t2 + 2);
  a.w[2] = 0.5f * (-3 * t3 + 4 * t2 + t);
  a.w[3] = 0.5f * (t3 - t2);
  a.dw[0] = 0.5f * (-3 * t2 + 4 * t - 1);
  a.dw[1] = 0.5f * (9 * t2 - 10 * t);
  a.dw[2] = 0.5f * (-9 * t2 + 8 * t + 1);
  a.dw[3] = 0.5f * (3 * t2 - 2 * t);
}

template <int Taps>
inline void make_axis(float u, int64_t n, bool periodic, Axis<Taps>& a) {
  if (periodic) periodic_axis(u, n, a);
  else if constexpr (Taps == 2) linear_axis(u, n, a);
  else cubic_axis(u, n, a);
}

template <int Taps, int NC>
void sample_points(const GridData& g, int order, const float* x, const float* y, const float* z,
                   size_t n, float* const* out) {
  const Domain::Affine& t = g.world_to_index();
  const int64_t nx = g.nx(), ny = g.ny(), nz = g.nz();
  const float* data = g.data();
  const float bg = g.background();
  const bool periodic = g.periodic();
  constexpr int kOut = NC * 4;
  for (size_t p = 0; p < n; ++p) {
    const float px = x[p], py = y[p], pz = z[p];
    const float u = t.a.m[0][0] * px + t.a.m[0][1] * py + t.a.m[0][2] * pz + t.b.x;
    const float v = t.a.m[1][0] * px + t.a.m[1][1] * py + t.a.m[1][2] * pz + t.b.y;
    const float w = t.a.m[2][0] * px + t.a.m[2][1] * py + t.a.m[2][2] * pz + t.b.z;
    // Written so NaN (and, for a periodic grid, infinity) fails the test and reads as
    // background.
    const bool inside = periodic ? std::isfinite(u) && std::isfinite(v) && std::isfinite(w)
                                 : u >= -0.5f && u <= float(nx) - 0.5f && v >= -0.5f &&
                                       v <= float(ny) - 0.5f && w >= -0.5f && w <= float(nz) - 0.5f;
    if (!inside) {
      for (int c = 0; c < NC; ++c) out[c][p] = bg;
      if (order > 0)
        for (int c = NC; c < kOut; ++c) out[c][p] = 0;
      continue;
    }
    Axis<Taps> ax, ay, az;
    make_axis(u, nx, periodic, ax);
    make_axis(v, ny, periodic, ay);
    make_axis(w, nz, periodic, az);
    float val[NC] = {}, du[NC] = {}, dv[NC] = {}, dw[NC] = {};
    for (int k = 0; k < Taps; ++k) {
      for (int j = 0; j < Taps; ++j) {
        const float* row = data + ((az.idx[k] * ny + ay.idx[j]) * nx) * NC;
        const float wjk = ay.w[j] * az.w[k];
        for (int i = 0; i < Taps; ++i) {
          const float* cell = row + ax.idx[i] * NC;
          const float wt = ax.w[i] * wjk;
          for (int c = 0; c < NC; ++c) val[c] += wt * cell[c];
          if (order > 0) {
            for (int c = 0; c < NC; ++c) {
              du[c] += ax.dw[i] * wjk * cell[c];
              dv[c] += ax.w[i] * ay.dw[j] * az.w[k] * cell[c];
              dw[c] += ax.w[i] * ay.w[j] * az.dw[k] * cell[c];
            }
          }
        }
      }
    }
    for (int c = 0; c < NC; ++c) out[c][p] = val[c];
    if (order > 0) {
      // World gradient: d/dx_i = sum_k A[k][i] d/du_k.
      for (int c = 0; c < NC; ++c) {
        for (int i = 0; i < 3; ++i) {
          const float gi = t.a.m[0][i] * du[c] + t.a.m[1][i] * dv[c] + t.a.m[2][i] * dw[c];
          out[NC + i * NC + c][p] = gi;
        }
      }
    }
  }
}

// The hot path of cacheread: trilinear values of a scalar grid, no derivatives.
void sample_linear_scalar(const GridData& g, const float* x, const float* y, const float* z, size_t n, float* out) {
  const Domain::Affine& t = g.world_to_index();
  const int64_t nx = g.nx(), ny = g.ny(), nz = g.nz();
  // An axis of one cell has nothing to interpolate: stride 0 reads the same cell twice.
  const int64_t sx = nx > 1 ? 1 : 0, sy = ny > 1 ? nx : 0, sz = nz > 1 ? nx * ny : 0;
  const float lx = float(nx - 1), ly = float(ny - 1), lz = float(nz - 1);
  const float hx = float(nx) - 0.5f, hy = float(ny) - 0.5f, hz = float(nz) - 0.5f;
  const float* data = g.data();
  const float bg = g.background();
  for (size_t p = 0; p < n; ++p) {
    const float px = x[p], py = y[p], pz = z[p];
    const float u = t.a.m[0][0] * px + t.a.m[0][1] * py + t.a.m[0][2] * pz + t.b.x;
    const float v = t.a.m[1][0] * px + t.a.m[1][1] * py + t.a.m[1][2] * pz + t.b.y;
    const float w = t.a.m[2][0] * px + t.a.m[2][1] * py + t.a.m[2][2] * pz + t.b.z;
    if (!(u >= -0.5f && u <= hx && v >= -0.5f && v <= hy && w >= -0.5f && w <= hz)) {
      out[p] = bg;
      continue;
    }
    const float cu = std::clamp(u, 0.0f, lx), cv = std::clamp(v, 0.0f, ly), cw = std::clamp(w, 0.0f, lz);
    const int64_t i = sx ? std::min(int64_t(cu), nx - 2) : 0;
    const int64_t j = sy ? std::min(int64_t(cv), ny - 2) : 0;
    const int64_t k = sz ? std::min(int64_t(cw), nz - 2) : 0;
    const float fx = cu - float(i), fy = cv - float(j), fz = cw - float(k);
    const float* c = data + (k * ny + j) * nx + i;
    const float c00 = c[0] + fx * (c[sx] - c[0]);
    const float c10 = c[sy] + fx * (c[sy + sx] - c[sy]);
    const float c01 = c[sz] + fx * (c[sz + sx] - c[sz]);
    const float c11 = c[sz + sy] + fx * (c[sz + sy + sx] - c[sz + sy]);
    const float c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    out[p] = c0 + fz * (c1 - c0);
  }
}

template <int Taps>
void sample_taps(const GridData& g, int order, const float* x, const float* y, const float* z,
                 size_t n, float* const* out) {
  switch (g.components()) {
    case 1: sample_points<Taps, 1>(g, order, x, y, z, n, out); return;
    case 3: sample_points<Taps, 3>(g, order, x, y, z, n, out); return;
    case 9: sample_points<Taps, 9>(g, order, x, y, z, n, out); return;
    default: return;
  }
}

}  // namespace

void sample_grid(const GridData& grid, Interpolation interpolation, int order, const float* x,
                 const float* y, const float* z, size_t n, float* const* out) {
  switch (interpolation) {
    case Interpolation::Linear:
      if (order == 0 && grid.components() == 1 && !grid.periodic()) {
        sample_linear_scalar(grid, x, y, z, n, out[0]);
        return;
      }
      sample_taps<2>(grid, order, x, y, z, n, out);
      return;
    case Interpolation::Cubic: sample_taps<4>(grid, order, x, y, z, n, out); return;
  }
}

}  // namespace felt
