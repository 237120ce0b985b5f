// Trilinear and Catmull-Rom kernels over dense and sparse grids.
#include "grid/sampler.h"

#include <algorithm>
#include <cmath>

#include "grid/sampler_avx2.h"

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
    a.w[0] = 1;
    a.w[1] = 0;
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

// An extrapolating grid's axis: the interpolant's taps at u clamped to the outermost
// centres, and how far u lies beyond them (d, in cells). Catmull-Rom takes the line's
// ghost values beyond the ends (p[-1] = 2 p[0] - p[1], p[n] = 2 p[n-1] - p[n-2]), folded
// into the weights of the cells they are made of: it then reproduces affine fields and
// leaves the outermost centre with the line's slope.
inline float extrapolating_axis(float u, int64_t n, Axis<2>& a) {
  const float c = std::clamp(u, 0.0f, float(std::max<int64_t>(n - 1, 0)));
  linear_axis(c, n, a);
  return n == 1 ? 0.0f : u - c;
}

inline float extrapolating_axis(float u, int64_t n, Axis<4>& a) {
  const float c = std::clamp(u, 0.0f, float(std::max<int64_t>(n - 1, 0)));
  cubic_axis(c, n, a);
  if (n == 1) return 0.0f;
  const int64_t i0 = std::min(int64_t(c), n - 2);
  if (i0 == 0) {
    a.idx[0] = 0;
    a.w[1] += 2 * a.w[0], a.w[2] -= a.w[0], a.w[0] = 0;
    a.dw[1] += 2 * a.dw[0], a.dw[2] -= a.dw[0], a.dw[0] = 0;
  }
  if (i0 + 2 == n) {
    a.idx[3] = n - 1;
    a.w[2] += 2 * a.w[3], a.w[1] -= a.w[3], a.w[3] = 0;
    a.dw[2] += 2 * a.dw[3], a.dw[1] -= a.dw[3], a.dw[3] = 0;
  }
  return u - c;
}

template <int Taps>
inline void make_axis(float u, int64_t n, bool periodic, Axis<Taps>& a) {
  if (periodic) periodic_axis(u, n, a);
  else if constexpr (Taps == 2) linear_axis(u, n, a);
  else cubic_axis(u, n, a);
}

// Where cell (i, j, k)'s NC components are: in a dense grid's array, or in the block
// its brick's table entry names. The kernels below read cells only through these, so
// both storages give the same arithmetic, and the same bits.
template <int NC>
struct DenseCells {
  const float* data;
  int64_t nx, ny;
  explicit DenseCells(const GridData& g) : data(g.data()), nx(g.nx()), ny(g.ny()) {}
  const float* operator()(int64_t i, int64_t j, int64_t k) const { return data + ((k * ny + j) * nx + i) * NC; }
};

template <int NC>
struct SparseCells {
  const uint32_t* table;
  const float* pool;
  int64_t bx, by;
  explicit SparseCells(const GridData& g)
      : table(g.sparse_bricks().table.data()),
        pool(g.sparse_bricks().pool.get()),
        bx(g.sparse_bricks().bx),
        by(g.sparse_bricks().by) {}
  const float* operator()(int64_t i, int64_t j, int64_t k) const {
    const size_t brick = size_t(((k >> 3) * by + (j >> 3)) * bx + (i >> 3));
    return pool + (size_t(table[brick]) * SparseBricks::kCells + SparseBricks::in_brick(i, j, k)) * NC;
  }
};

// The interpolant at point p from its axes' taps: the values, and (order 1) their world
// gradients.
template <int Taps, int NC, class Cells>
inline void interpolate(const Cells& cells, const Domain::Affine& t, int order, const Axis<Taps>& ax,
                        const Axis<Taps>& ay, const Axis<Taps>& az, float* const* out, size_t p) {
  float val[NC] = {}, du[NC] = {}, dv[NC] = {}, dw[NC] = {};
  for (int k = 0; k < Taps; ++k) {
    for (int j = 0; j < Taps; ++j) {
      const float wjk = ay.w[j] * az.w[k];
      for (int i = 0; i < Taps; ++i) {
        const float* cell = cells(ax.idx[i], ay.idx[j], az.idx[k]);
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
    for (int c = 0; c < NC; ++c)
      for (int i = 0; i < 3; ++i)
        out[NC + i * NC + c][p] = t.a.m[0][i] * du[c] + t.a.m[1][i] * dv[c] + t.a.m[2][i] * dw[c];
  }
}

// The index-space position of point p.
struct Index {
  float u, v, w;
};
inline Index index_of(const Domain::Affine& t, float px, float py, float pz) {
  return {t.a.m[0][0] * px + t.a.m[0][1] * py + t.a.m[0][2] * pz + t.b.x,
          t.a.m[1][0] * px + t.a.m[1][1] * py + t.a.m[1][2] * pz + t.b.y,
          t.a.m[2][0] * px + t.a.m[2][1] * py + t.a.m[2][2] * pz + t.b.z};
}

// What a grid reads outside its cells at point p: the background with a zero gradient,
// or NaN (value and gradient) at a NaN position, which is nowhere. A position infinitely
// far (or made NaN only by a rotated domain's 0 * inf) is outside.
inline bool nan_position(float x, float y, float z) { return std::isnan(x) || std::isnan(y) || std::isnan(z); }

template <int NC>
inline void put_outside(const GridData& g, int order, float* const* out, size_t p, bool nan) {
  for (int c = 0; c < NC; ++c) out[c][p] = nan ? NAN : g.background(c);
  if (order > 0)
    for (int c = NC; c < NC * 4; ++c) out[c][p] = nan ? NAN : 0.0f;
}

template <int Taps, int NC, class Cells>
void sample_points(const GridData& g, int order, const float* x, const float* y, const float* z, size_t n,
                   float* const* out) {
  const Domain::Affine& t = g.world_to_index();
  const int64_t nx = g.nx(), ny = g.ny(), nz = g.nz();
  const Cells cells(g);
  const bool periodic = g.periodic();
  for (size_t p = 0; p < n; ++p) {
    const auto [u, v, w] = index_of(t, x[p], y[p], z[p]);
    // Written so NaN (and, for a periodic grid, infinity) fails the test.
    const bool inside = periodic ? std::isfinite(u) && std::isfinite(v) && std::isfinite(w)
                                 : u >= -0.5f && u <= float(nx) - 0.5f && v >= -0.5f && v <= float(ny) - 0.5f &&
                                       w >= -0.5f && w <= float(nz) - 0.5f;
    if (!inside) {
      put_outside<NC>(g, order, out, p, nan_position(x[p], y[p], z[p]));
      continue;
    }
    Axis<Taps> ax, ay, az;
    make_axis(u, nx, periodic, ax);
    make_axis(v, ny, periodic, ay);
    make_axis(w, nz, periodic, az);
    interpolate<Taps, NC>(cells, t, order, ax, ay, az, out, p);
  }
}

// An extrapolating grid: beyond its outermost centres the value is the interpolant's
// first-order Taylor expansion about the nearest point q of their hull,
// v(q) + sum over axes a of d_a dv/du_a(q). That is continuous, exact for affine fields,
// and amplifies the samples' rounding only in proportion to d (the interpolant itself
// continued out, with products of d's along several axes, would amplify it by their
// product). Its gradient: along an axis beyond the hull the slope at q; along one
// inside, the interpolant's derivative plus the d-weighted mixed derivatives.
template <int Taps, int NC, class Cells>
void sample_extrapolating(const GridData& g, int order, const float* x, const float* y, const float* z, size_t n,
                          float* const* out) {
  const Domain::Affine& t = g.world_to_index();
  const int64_t nx = g.nx(), ny = g.ny(), nz = g.nz();
  const Cells cells(g);
  for (size_t p = 0; p < n; ++p) {
    const auto [u, v, w] = index_of(t, x[p], y[p], z[p]);
    if (!(std::isfinite(u) && std::isfinite(v) && std::isfinite(w))) {
      put_outside<NC>(g, order, out, p, nan_position(x[p], y[p], z[p]));
      continue;
    }
    Axis<Taps> ax, ay, az;
    const float dx = extrapolating_axis(u, nx, ax), dy = extrapolating_axis(v, ny, ay),
                dz = extrapolating_axis(w, nz, az);
    if (dx == 0 && dy == 0 && dz == 0) {  // inside the hull (most points): the interpolant itself
      interpolate<Taps, NC>(cells, t, order, ax, ay, az, out, p);
      continue;
    }
    // val accumulates v(q) + sum d_a dv/du_a(q); g[a] the gradient along index axis a.
    float val[NC] = {}, gu[NC] = {}, gv[NC] = {}, gw[NC] = {};
    for (int k = 0; k < Taps; ++k) {
      for (int j = 0; j < Taps; ++j) {
        for (int i = 0; i < Taps; ++i) {
          const float* cell = cells(ax.idx[i], ay.idx[j], az.idx[k]);
          const float wx = ax.w[i], wy = ay.w[j], wz = az.w[k];
          const float sx = ax.dw[i] * wy * wz, sy = wx * ay.dw[j] * wz, sz = wx * wy * az.dw[k];
          const float wt = wx * wy * wz + dx * sx + dy * sy + dz * sz;
          for (int c = 0; c < NC; ++c) val[c] += wt * cell[c];
          if (order > 0) {
            // Mixed terms only along axes inside the hull (d = 0 there, so an axis
            // beyond it adds nothing to its own slope).
            const float mx = dy * ax.dw[i] * ay.dw[j] * wz + dz * ax.dw[i] * wy * az.dw[k];
            const float my = dx * ax.dw[i] * ay.dw[j] * wz + dz * wx * ay.dw[j] * az.dw[k];
            const float mz = dx * ax.dw[i] * wy * az.dw[k] + dy * wx * ay.dw[j] * az.dw[k];
            const float tx = sx + (dx == 0 ? mx : 0), ty = sy + (dy == 0 ? my : 0), tz = sz + (dz == 0 ? mz : 0);
            for (int c = 0; c < NC; ++c) {
              gu[c] += tx * cell[c];
              gv[c] += ty * cell[c];
              gw[c] += tz * cell[c];
            }
          }
        }
      }
    }
    for (int c = 0; c < NC; ++c) out[c][p] = val[c];
    if (order > 0)
      for (int c = 0; c < NC; ++c)
        for (int i = 0; i < 3; ++i)
          out[NC + i * NC + c][p] = t.a.m[0][i] * gu[c] + t.a.m[1][i] * gv[c] + t.a.m[2][i] * gw[c];
  }
}

// The hot path of cacheread: trilinear values of a scalar grid, no derivatives.
// gather(i, j, k, c) reads the eight taps of the cell (i, j, k) starts, c[dz * 4 + dy * 2 + dx]
// (an axis of one cell has nothing to interpolate: its taps repeat).
template <class Gather>
void sample_linear_scalar(const GridData& g, const float* x, const float* y, const float* z, size_t n, float* out,
                          Gather&& gather) {
  const Domain::Affine& t = g.world_to_index();
  const int64_t nx = g.nx(), ny = g.ny(), nz = g.nz();
  const float lx = float(nx - 1), ly = float(ny - 1), lz = float(nz - 1);
  const float hx = float(nx) - 0.5f, hy = float(ny) - 0.5f, hz = float(nz) - 0.5f;
  const float bg = g.background();
  for (size_t p = 0; p < n; ++p) {
    const auto [u, v, w] = index_of(t, x[p], y[p], z[p]);
    if (!(u >= -0.5f && u <= hx && v >= -0.5f && v <= hy && w >= -0.5f && w <= hz)) {
      out[p] = nan_position(x[p], y[p], z[p]) ? NAN : bg;
      continue;
    }
    const float cu = std::clamp(u, 0.0f, lx), cv = std::clamp(v, 0.0f, ly), cw = std::clamp(w, 0.0f, lz);
    const int64_t i = nx > 1 ? std::min(int64_t(cu), nx - 2) : 0;
    const int64_t j = ny > 1 ? std::min(int64_t(cv), ny - 2) : 0;
    const int64_t k = nz > 1 ? std::min(int64_t(cw), nz - 2) : 0;
    const float fx = cu - float(i), fy = cv - float(j), fz = cw - float(k);
    float c[8];
    gather(i, j, k, c);
    const float c00 = c[0] + fx * (c[1] - c[0]);
    const float c10 = c[2] + fx * (c[3] - c[2]);
    const float c01 = c[4] + fx * (c[5] - c[4]);
    const float c11 = c[6] + fx * (c[7] - c[6]);
    const float c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    out[p] = c0 + fz * (c1 - c0);
  }
}

void sample_linear_scalar_dense(const GridData& g, const float* x, const float* y, const float* z, size_t n,
                                float* out) {
  const size_t done = sample_linear_scalar_dense_avx2(g, x, y, z, n, out);  // eight lanes at a time
  x += done, y += done, z += done, out += done, n -= done;
  const int64_t nx = g.nx(), ny = g.ny();
  const int64_t sx = nx > 1 ? 1 : 0, sy = ny > 1 ? nx : 0, sz = g.nz() > 1 ? nx * ny : 0;
  const float* data = g.data();
  sample_linear_scalar(g, x, y, z, n, out, [&](int64_t i, int64_t j, int64_t k, float* c) {
    const float* b = data + (k * ny + j) * nx + i;
    c[0] = b[0], c[1] = b[sx], c[2] = b[sy], c[3] = b[sy + sx];
    c[4] = b[sz], c[5] = b[sz + sx], c[6] = b[sz + sy], c[7] = b[sz + sy + sx];
  });
}

// A sparse grid's taps. Most samples (343 in 512 of a uniform spread) have all eight in
// one brick: one table look-up, then strides inside its block; the others look up the
// brick each tap steps into.
void sample_linear_scalar_sparse(const GridData& g, const float* x, const float* y, const float* z, size_t n,
                                 float* out) {
  const int64_t ax = g.nx() > 1, ay = g.ny() > 1, az = g.nz() > 1;
  const SparseCells<1> cells(g);
  const size_t step[3] = {1, size_t(cells.bx), size_t(cells.bx * cells.by)};
  sample_linear_scalar(g, x, y, z, n, out, [&](int64_t i, int64_t j, int64_t k, float* c) {
    const int64_t li = i & 7, lj = j & 7, lk = k & 7;
    const size_t brick = size_t(((k >> 3) * cells.by + (j >> 3)) * cells.bx + (i >> 3));
    if ((li < 7 || !ax) && (lj < 7 || !ay) && (lk < 7 || !az)) {
      const float* b = cells.pool + size_t(cells.table[brick]) * SparseBricks::kCells + size_t((lk * 8 + lj) * 8 + li);
      const int64_t sx = ax, sy = ay * 8, sz = az * 64;
      c[0] = b[0], c[1] = b[sx], c[2] = b[sy], c[3] = b[sy + sx];
      c[4] = b[sz], c[5] = b[sz + sx], c[6] = b[sz + sy], c[7] = b[sz + sy + sx];
      return;
    }
    for (int d = 0; d < 8; ++d) {
      const int64_t ui = li + (d & 1 ? ax : 0), uj = lj + (d & 2 ? ay : 0), uk = lk + (d & 4 ? az : 0);
      const size_t b = brick + size_t(ui >> 3) * step[0] + size_t(uj >> 3) * step[1] + size_t(uk >> 3) * step[2];
      c[d] =
          cells.pool[size_t(cells.table[b]) * SparseBricks::kCells + size_t(((uk & 7) * 8 + (uj & 7)) * 8 + (ui & 7))];
    }
  });
}

template <int Taps, template <int> class Cells>
void sample_taps(const GridData& g, int order, const float* x, const float* y, const float* z, size_t n,
                 float* const* out) {
  if (g.outside() == Outside::Extrapolate) {
    switch (g.components()) {
      case 1: sample_extrapolating<Taps, 1, Cells<1>>(g, order, x, y, z, n, out); return;
      case 3: sample_extrapolating<Taps, 3, Cells<3>>(g, order, x, y, z, n, out); return;
      case 9: sample_extrapolating<Taps, 9, Cells<9>>(g, order, x, y, z, n, out); return;
      default: return;
    }
  }
  switch (g.components()) {
    case 1: sample_points<Taps, 1, Cells<1>>(g, order, x, y, z, n, out); return;
    case 3: sample_points<Taps, 3, Cells<3>>(g, order, x, y, z, n, out); return;
    case 9: sample_points<Taps, 9, Cells<9>>(g, order, x, y, z, n, out); return;
    default: return;
  }
}

template <int Taps>
void sample_taps(const GridData& g, int order, const float* x, const float* y, const float* z, size_t n,
                 float* const* out) {
  if (g.sparse()) sample_taps<Taps, SparseCells>(g, order, x, y, z, n, out);
  else sample_taps<Taps, DenseCells>(g, order, x, y, z, n, out);
}

}  // namespace

void sample_grid(const GridData& grid, Interpolation interpolation, int order, const float* x, const float* y,
                 const float* z, size_t n, float* const* out) {
  switch (interpolation) {
    case Interpolation::Linear:
      if (order == 0 && grid.components() == 1 && grid.outside() == Outside::Background) {
        if (grid.sparse()) sample_linear_scalar_sparse(grid, x, y, z, n, out[0]);
        else sample_linear_scalar_dense(grid, x, y, z, n, out[0]);
        return;
      }
      if (order == 1 && grid.components() == 1 && grid.outside() == Outside::Background && !grid.sparse()) {
        const size_t done = sample_linear_gradient_scalar_dense_avx2(grid, x, y, z, n, out);  // eight lanes at a time
        float* const rest[4] = {out[0] + done, out[1] + done, out[2] + done, out[3] + done};
        sample_taps<2>(grid, order, x + done, y + done, z + done, n - done, rest);
        return;
      }
      sample_taps<2>(grid, order, x, y, z, n, out);
      return;
    case Interpolation::Cubic:
      if (order == 0 && grid.components() == 1 && !grid.sparse() &&
          (grid.outside() == Outside::Background || grid.outside() == Outside::Periodic)) {
        const size_t done = sample_cubic_scalar_dense_avx2(grid, x, y, z, n, out[0]);  // eight lanes at a time
        float* const rest = out[0] + done;
        sample_taps<4>(grid, order, x + done, y + done, z + done, n - done, &rest);
        return;
      }
      sample_taps<4>(grid, order, x, y, z, n, out);
      return;
  }
}

}  // namespace felt
