// ParticleField: a counting-sorted cell index over the particles, queried cell by cell,
// and per-cell bounds for the interval evaluator.
#include "particles/particle_field.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "particles/kernel.h"
#include "util/error.h"
#include "util/memory_limit.h"

// clang spells "built with a sanitizer" with __has_feature.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define FELT_HAS_SANITIZER 1
#endif
#endif
#ifndef FELT_HAS_SANITIZER
#define FELT_HAS_SANITIZER 0
#endif

namespace felt {

namespace {

// Eight lanes of floats: a point's kernel sum is accumulated lane by lane over its
// candidates, a fixed order whatever the thread count.
using Lanes = float __attribute__((vector_size(32)));
constexpr int kLanes = 8;

constexpr int64_t kBrick = 8;        // cells per brick edge, for bounds over large boxes
constexpr int64_t kExactCells = 64;  // boxes of at most this many cells get per-particle bounds

// A double sum rounded outward to float (exact zeros stay zero: no support, no value).
float down(double v) { return v == 0 ? 0.0f : std::nextafter(float(v), -std::numeric_limits<float>::infinity()); }
float up(double v) { return v == 0 ? 0.0f : std::nextafter(float(v), std::numeric_limits<float>::infinity()); }

// The distance from v to the interval [lo, hi] (0 inside it).
inline float gap(float v, float lo, float hi) { return v < lo ? lo - v : (v > hi ? v - hi : 0.0f); }

}  // namespace

ParticleField::ParticleField(const std::vector<Vec3>& positions, const std::vector<float>& radii,
                             const std::vector<float>& values, int components, std::string what)
    : components_(components), what_(std::move(what)) {
  FELT_ASSERT(components == 1 || components == 3);
  const size_t n = positions.size();
  FELT_ASSERT(radii.size() == n && values.size() == n * size_t(components));
  if (n >= std::numeric_limits<uint32_t>::max()) throw Error("a particle field holds at most 2^32 - 2 particles");
  Vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
  min_radius_ = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const Vec3& p = positions[i];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
      throw Error("particle " + std::to_string(i) + " has a position that is not finite");
    if (std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)}) > kMostParticleCoordinate) {
      char at[96];
      std::snprintf(at, sizeof at, "(%g, %g, %g)", double(p.x), double(p.y), double(p.z));
      throw Error("particle " + std::to_string(i) + " at " + at + " is more than 1e18 from the origin, beyond what " +
                  "a particle field indexes");
    }
    for (int c = 0; c < components; ++c)
      if (!std::isfinite(values[i * size_t(components) + size_t(c)]))
        throw Error("particle " + std::to_string(i) + " has a " + what_ + " that is not finite");
    lo = Vec3(std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z));
    hi = Vec3(std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z));
    max_radius_ = std::max(max_radius_, radii[i]);
    min_radius_ = std::min(min_radius_, radii[i]);
  }
  if (n == 0) {
    min_radius_ = max_radius_ = 1;
    return;
  }
  check_allocation(double(n) * (6 + components) * 4, "a particle field of " + std::to_string(n) + " particles");
  // Cells of half the largest radius: a query scans the rows of cells within a radius,
  // about 12 r^3 of particles instead of 27 r^3 with cells of a radius. Coarser when the
  // particles are spread so thinly that the cells would outnumber them 8 to 1.
  // The count is taken in double before any conversion: particles 1e18 apart with a
  // radius of 1e-12 ask for 1e30 cells per axis, and the loop coarsens them (a few hundred
  // steps at most) until they fit.
  cell_ = max_radius_;
  for (;;) {
    double cells = 1, span[3];
    for (int a = 0; a < 3; ++a) {
      span[a] = std::floor((double(hi[a]) - double(lo[a]) + 2 * (double(max_radius_) + cell_)) / cell_) + 1;
      cells *= span[a];
    }
    if (cells <= 8.0 * double(n) + 65536) {
      origin_ = lo - Vec3(max_radius_ + cell_);  // padded: beyond the cells the field is 0
      for (int a = 0; a < 3; ++a) dims_[size_t(a)] = int64_t(span[a]);
      break;
    }
    cell_ *= 1.26f;
  }
  const int64_t cells = dims_[0] * dims_[1] * dims_[2];
  auto cell_of = [&](const Vec3& p) {
    int64_t ijk[3];
    for (int a = 0; a < 3; ++a)
      ijk[a] = std::clamp<int64_t>(int64_t(std::floor((p[a] - origin_[a]) / cell_)), 0, dims_[size_t(a)] - 1);
    return (ijk[2] * dims_[1] + ijk[1]) * dims_[0] + ijk[0];
  };
  // Counting sort, stable: the order within a cell is the particles' own.
  cell_start_.assign(size_t(cells) + 1, 0);
  std::vector<int64_t> cell_id(n);
  for (size_t i = 0; i < n; ++i) ++cell_start_[size_t(cell_id[i] = cell_of(positions[i])) + 1];
  for (int64_t c = 0; c < cells; ++c) cell_start_[size_t(c) + 1] += cell_start_[size_t(c)];
  std::vector<uint32_t> order(n);
  {
    std::vector<uint32_t> slot(cell_start_.begin(), cell_start_.end() - 1);
    for (size_t i = 0; i < n; ++i) order[slot[size_t(cell_id[i])]++] = uint32_t(i);
  }
  px_.resize(n), py_.resize(n), pz_.resize(n), inv_h2_.resize(n), h_.resize(n), value_.resize(n * size_t(components));
  for (size_t s = 0; s < n; ++s) {
    const size_t i = order[s];
    px_[s] = positions[i].x, py_[s] = positions[i].y, pz_[s] = positions[i].z;
    h_[s] = radii[i];
    inv_h2_[s] = 1.0f / (radii[i] * radii[i]);
    for (int c = 0; c < components; ++c) {
      const float v = values[i * size_t(components) + size_t(c)];
      value_[size_t(c) * n + s] = v;
      mass_[size_t(c)] += double(v) * kernel_volume(radii[i]);
    }
  }
  // Per-cell bounds: every particle adds its value's sign parts to the cells its
  // support's box reaches.
  std::vector<double> sum_hi(size_t(cells) * size_t(components), 0.0), sum_lo(sum_hi.size(), 0.0);
  for (size_t s = 0; s < n; ++s) {
    const float plo[3] = {px_[s] - h_[s], py_[s] - h_[s], pz_[s] - h_[s]},
                phi[3] = {px_[s] + h_[s], py_[s] + h_[s], pz_[s] + h_[s]};
    const Range r = cells_near(plo, phi);
    for (int c = 0; c < components; ++c) {
      const double v = value_[size_t(c) * n + s];
      for (int64_t k = r.lo[2]; k <= r.hi[2]; ++k)
        for (int64_t j = r.lo[1]; j <= r.hi[1]; ++j)
          for (int64_t i = r.lo[0]; i <= r.hi[0]; ++i) {
            const size_t at = size_t(c) * size_t(cells) + size_t((k * dims_[1] + j) * dims_[0] + i);
            (v > 0 ? sum_hi[at] : sum_lo[at]) += v;
          }
    }
  }
  cell_hi_.resize(sum_hi.size()), cell_lo_.resize(sum_hi.size());
  for (size_t i = 0; i < sum_hi.size(); ++i) cell_hi_[i] = up(sum_hi[i]), cell_lo_[i] = down(sum_lo[i]);
  for (int a = 0; a < 3; ++a) brick_dims_[size_t(a)] = (dims_[size_t(a)] + kBrick - 1) / kBrick;
  const int64_t bricks = brick_dims_[0] * brick_dims_[1] * brick_dims_[2];
  brick_hi_.assign(size_t(bricks) * size_t(components), 0.0f), brick_lo_.assign(brick_hi_.size(), 0.0f);
  for (int c = 0; c < components; ++c)
    for (int64_t k = 0; k < dims_[2]; ++k)
      for (int64_t j = 0; j < dims_[1]; ++j)
        for (int64_t i = 0; i < dims_[0]; ++i) {
          const size_t cell = size_t(c) * size_t(cells) + size_t((k * dims_[1] + j) * dims_[0] + i);
          const size_t b = size_t(c) * size_t(bricks) +
                           size_t(((k / kBrick) * brick_dims_[1] + j / kBrick) * brick_dims_[0] + i / kBrick);
          brick_hi_[b] = std::max(brick_hi_[b], cell_hi_[cell]);
          brick_lo_[b] = std::min(brick_lo_[b], cell_lo_[cell]);
        }
}

ParticleField::Range ParticleField::cells_near(const float lo[3], const float hi[3]) const {
  Range r{};
  for (int a = 0; a < 3; ++a) {
    float l = (lo[a] - origin_[a]) / cell_, h = (hi[a] - origin_[a]) / cell_;
    const float last = float(dims_[size_t(a)] - 1);
    if (std::isnan(l)) l = -1;  // a NaN end reaches as far as it can
    if (std::isnan(h)) h = last + 1;
    r.lo[a] = int64_t(std::floor(std::clamp(l, -1.0f, last + 1)));
    r.hi[a] = int64_t(std::floor(std::clamp(h, -1.0f, last + 1)));
    r.lo[a] = std::max<int64_t>(r.lo[a], 0);
    r.hi[a] = std::min<int64_t>(r.hi[a], dims_[size_t(a)] - 1);
  }
  return r;
}

// Value (Order 0), gradient (1) and Hessian (2) of the scalar sum at each point. The
// points are taken cell by cell of the index: a cell's candidates, the particles of the
// 27 cells around it (cells are at least a radius wide), are gathered once into
// contiguous arrays padded with zero-valued particles to whole lanes, then every point
// of the cell sums them eight at a time. A point's sum depends only on its cell's
// candidate list, so it has the same bits however the points are batched.
template <int Order>
__attribute__((always_inline)) inline void sum_kernels(const ParticleField::Index& ix, const float* x, const float* y,
                                                       const float* z, size_t n, float* const* out) {
  constexpr int kOut = Order == 0 ? 1 : (Order == 1 ? 4 : 10);
  struct Keyed {
    int64_t cell;
    size_t q;
  };
  thread_local std::vector<Keyed> keyed;
  thread_local std::vector<float> cand[5];  // x, y, z, 1/h^2, value
  keyed.clear();
  const float inv_cell = 1 / ix.cell;
  for (size_t q = 0; q < n; ++q) {
    const float at[3] = {x[q], y[q], z[q]};
    int64_t c[3];
    bool inside = ix.count > 0;
    for (int a = 0; a < 3 && inside; ++a) {
      const float u = (at[a] - ix.origin[a]) * inv_cell;
      inside = u >= 0 && u < float(ix.dims[a]);  // false for NaN; beyond the padded cells the field is 0
      if (inside) c[a] = std::min(int64_t(u), ix.dims[a] - 1);
    }
    if (inside) {
      keyed.push_back({(c[2] * ix.dims[1] + c[1]) * ix.dims[0] + c[0], q});
    } else {
      for (int o = 0; o < kOut; ++o) out[o][q] = 0;
    }
  }
  std::sort(keyed.begin(), keyed.end(),
            [](const Keyed& a, const Keyed& b) { return a.cell < b.cell || (a.cell == b.cell && a.q < b.q); });
  const Lanes zero = {};
  for (size_t g = 0; g < keyed.size();) {
    const int64_t cell = keyed[g].cell;
    size_t g_end = g;
    while (g_end < keyed.size() && keyed[g_end].cell == cell) ++g_end;
    const int64_t i = cell % ix.dims[0], j = (cell / ix.dims[0]) % ix.dims[1], k = cell / (ix.dims[0] * ix.dims[1]);
    size_t ranges[9][2], m = 0, nr = 0;
    for (int64_t kk = std::max<int64_t>(k - 1, 0); kk <= std::min(k + 1, ix.dims[2] - 1); ++kk)
      for (int64_t jj = std::max<int64_t>(j - 1, 0); jj <= std::min(j + 1, ix.dims[1] - 1); ++jj) {
        const int64_t row = (kk * ix.dims[1] + jj) * ix.dims[0];
        ranges[nr][0] = ix.cell_start[row + std::max<int64_t>(i - 1, 0)];
        ranges[nr][1] = ix.cell_start[row + std::min(i + 1, ix.dims[0] - 1) + 1];
        m += ranges[nr][1] - ranges[nr][0], ++nr;
      }
    // Zero-valued padding to whole groups of lanes: it adds exact zeros.
    const size_t padded = (m + kLanes - 1) / kLanes * kLanes;
    const float* from[5] = {ix.px, ix.py, ix.pz, ix.inv_h2, ix.value};
    for (int a = 0; a < 5; ++a) {
      if (cand[a].size() < padded) cand[a].resize(padded + 64);
      float* to = cand[a].data();
      for (size_t r = 0; r < nr; ++r) {
        const size_t count = ranges[r][1] - ranges[r][0];
        if (count > 0) std::memcpy(to, from[a] + ranges[r][0], count * sizeof(float));
        to += count;
      }
      std::fill(to, cand[a].data() + padded, 0.0f);
    }
    m = padded;
    const float *px = cand[0].data(), *py = cand[1].data(), *pz = cand[2].data(), *ih = cand[3].data(),
                *val = cand[4].data();
    for (size_t t = g; t < g_end; ++t) {
      const size_t q = keyed[t].q;
      Lanes acc[kOut];
      for (Lanes& a : acc) a = zero;
      const Lanes vx = zero + x[q], vy = zero + y[q], vz = zero + z[q];
      for (size_t p = 0; p < m; p += kLanes) {
        Lanes gx, gy, gz, h, v;
        std::memcpy(&gx, px + p, sizeof gx), std::memcpy(&gy, py + p, sizeof gy), std::memcpy(&gz, pz + p, sizeof gz);
        std::memcpy(&h, ih + p, sizeof h), std::memcpy(&v, val + p, sizeof v);
        const Lanes dx = vx - gx, dy = vy - gy, dz = vz - gz;
        Lanes w = 1.0f - (dx * dx + dy * dy + dz * dz) * h;
        w = w > 0 ? w : zero;
        acc[0] += v * (w * w * w);
        if constexpr (Order >= 1) {
          const Lanes d1 = -6.0f * v * h * (w * w);
          acc[1] += d1 * dx, acc[2] += d1 * dy, acc[3] += d1 * dz;
          if constexpr (Order == 2) {
            const Lanes d2 = 24.0f * v * h * h * w;
            acc[4] += d2 * dx * dx + d1, acc[5] += d2 * dx * dy, acc[6] += d2 * dx * dz;
            acc[7] += d2 * dy * dy + d1, acc[8] += d2 * dy * dz, acc[9] += d2 * dz * dz + d1;
          }
        }
      }
      for (int o = 0; o < kOut; ++o) {
        float sum = 0;
        for (int l = 0; l < kLanes; ++l) sum += acc[o][l];
        out[o][q] = sum;
      }
    }
    g = g_end;
  }
}

// One build for AVX2 and one for x86-64's baseline, chosen when the program loads. The
// lanes are eight wide in both (two SSE registers in the baseline build), each lane the
// same operations without contraction: both give the same bits.
// Not under the sanitizers: the clones are chosen by an ifunc resolver, which runs while
// the program is relocated, before ThreadSanitizer's runtime is up (it crashed there).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__) || FELT_HAS_SANITIZER
#define FELT_KERNEL_CLONES
#else
#define FELT_KERNEL_CLONES __attribute__((target_clones("avx2", "default")))
#endif
FELT_KERNEL_CLONES void sum_kernels_0(const ParticleField::Index& ix, const float* x, const float* y, const float* z,
                                      size_t n, float* const* out) {
  sum_kernels<0>(ix, x, y, z, n, out);
}
FELT_KERNEL_CLONES void sum_kernels_1(const ParticleField::Index& ix, const float* x, const float* y, const float* z,
                                      size_t n, float* const* out) {
  sum_kernels<1>(ix, x, y, z, n, out);
}
FELT_KERNEL_CLONES void sum_kernels_2(const ParticleField::Index& ix, const float* x, const float* y, const float* z,
                                      size_t n, float* const* out) {
  sum_kernels<2>(ix, x, y, z, n, out);
}

ParticleField::Index ParticleField::index() const {
  return Index{px_.data(),
               py_.data(),
               pz_.data(),
               inv_h2_.data(),
               value_.data(),
               cell_start_.data(),
               h_.size(),
               max_radius_,
               cell_,
               origin_,
               {dims_[0], dims_[1], dims_[2]}};
}

void ParticleField::eval(int order, const float* x, const float* y, const float* z, size_t n, float* const* out) const {
  Index ix = index();
  if (components_ == 1) {
    if (order == 0) return sum_kernels_0(ix, x, y, z, n, out);
    if (order == 1) return sum_kernels_1(ix, x, y, z, n, out);
    return sum_kernels_2(ix, x, y, z, n, out);
  }
  // A vector field is three scalar sums, one per component: value j, and with order 1
  // its gradient, d value_j / d x_i at 3 + 3i + j.
  for (int j = 0; j < 3; ++j) {
    ix.value = value_.data() + size_t(j) * h_.size();
    if (order == 0) {
      float* const one[1] = {out[j]};
      sum_kernels_0(ix, x, y, z, n, one);
    } else {
      float* const four[4] = {out[j], out[3 + j], out[6 + j], out[9 + j]};
      sum_kernels_1(ix, x, y, z, n, four);
    }
  }
}

void ParticleField::bounds(const Bound& x, const Bound& y, const Bound& z, Bound* out) const {
  // A NaN position evaluates to 0, inside the bounds of the unbounded box.
  const bool nan_pos = x.nan || y.nan || z.nan;
  const Interval b[3] = {nan_pos ? Interval::everything() : x.v, nan_pos ? Interval::everything() : y.v,
                         nan_pos ? Interval::everything() : z.v};
  bound_box(b, out);
}

void ParticleField::bound_box(const Interval b[3], Bound* out) const {
  for (int c = 0; c < components_; ++c) out[c] = Bound{Interval(0.0f), false};
  if (h_.empty()) return;
  const float lo[3] = {b[0].lo, b[1].lo, b[2].lo}, hi[3] = {b[0].hi, b[1].hi, b[2].hi};
  const Range r = cells_near(lo, hi);
  double covered = 1;
  for (int a = 0; a < 3; ++a) {
    if (r.lo[a] > r.hi[a] || !(hi[a] >= origin_[a]) || !(lo[a] <= origin_[a] + float(dims_[size_t(a)]) * cell_))
      return;  // no support
    covered *= double(r.hi[a] - r.lo[a] + 1);
  }
  const int64_t cells = dims_[0] * dims_[1] * dims_[2];
  const size_t count = h_.size();
  if (covered <= double(kExactCells)) {
    // Every particle within a radius of the box: its kernel over the box lies between
    // its values at the box's farthest and nearest points.
    const float R = max_radius_;
    const float elo[3] = {lo[0] - R, lo[1] - R, lo[2] - R}, ehi[3] = {hi[0] + R, hi[1] + R, hi[2] + R};
    const Range e = cells_near(elo, ehi);
    double sum_lo[3] = {}, sum_hi[3] = {};
    for (int64_t k = e.lo[2]; k <= e.hi[2]; ++k)
      for (int64_t j = e.lo[1]; j <= e.hi[1]; ++j) {
        const int64_t row = (k * dims_[1] + j) * dims_[0];
        for (size_t p = cell_start_[size_t(row + e.lo[0])], end = cell_start_[size_t(row + e.hi[0] + 1)]; p < end;
             ++p) {
          const float pp[3] = {px_[p], py_[p], pz_[p]};
          double near2 = 0, far2 = 0;
          for (int a = 0; a < 3; ++a) {
            const double g = gap(pp[a], lo[a], hi[a]), f = std::max(double(pp[a]) - lo[a], double(hi[a]) - pp[a]);
            near2 += g * g, far2 += f * f;
          }
          const double ih = 1.0 / (double(h_[p]) * h_[p]);
          const double tn = std::max(0.0, 1 - near2 * ih), tf = std::max(0.0, 1 - far2 * ih);
          const double kn = tn * tn * tn, kf = tf * tf * tf;
          for (int c = 0; c < components_; ++c) {
            const double v = value_[size_t(c) * count + p];
            sum_lo[c] += v > 0 ? v * kf : v * kn;
            sum_hi[c] += v > 0 ? v * kn : v * kf;
          }
        }
      }
    for (int c = 0; c < components_; ++c) out[c].v = Interval(down(sum_lo[c]), up(sum_hi[c]));
    return;
  }
  const bool use_bricks = covered > 4096;
  const std::array<int64_t, 3>& dims = use_bricks ? brick_dims_ : dims_;
  const std::vector<float>& H = use_bricks ? brick_hi_ : cell_hi_;
  const std::vector<float>& L = use_bricks ? brick_lo_ : cell_lo_;
  const int64_t total = use_bricks ? brick_dims_[0] * brick_dims_[1] * brick_dims_[2] : cells;
  const int64_t div = use_bricks ? kBrick : 1;
  for (int c = 0; c < components_; ++c) {
    float l = 0, h = 0;
    for (int64_t k = r.lo[2] / div; k <= r.hi[2] / div; ++k)
      for (int64_t j = r.lo[1] / div; j <= r.hi[1] / div; ++j)
        for (int64_t i = r.lo[0] / div; i <= r.hi[0] / div; ++i) {
          const size_t at = size_t(c) * size_t(total) + size_t((k * dims[1] + j) * dims[0] + i);
          h = std::max(h, H[at]), l = std::min(l, L[at]);
        }
    out[c].v = Interval(l, h);
  }
}

std::string ParticleField::describe() const {
  return "particles " + std::to_string(h_.size()) + " (" + what_ + "), radius up to " + std::to_string(max_radius_);
}

namespace {

// An attribute's values, particle-major, and its component count; a missing "density"
// counts 1 for every particle.
std::vector<float> attribute_values(const ParticleSet& particles, const std::string& attribute, int& components) {
  components = 1;
  if (particles.vectors.count(attribute)) {
    components = 3;
    std::vector<float> values;
    values.reserve(particles.count() * 3);
    for (const Vec3& v : particles.vectors.at(attribute)) values.insert(values.end(), {v.x, v.y, v.z});
    return values;
  }
  if (attribute == "density" && !particles.scalars.count(attribute)) return std::vector<float>(particles.count(), 1.0f);
  return particles.scalar(attribute);
}

}  // namespace

Field particle_field(const ParticleSet& particles, const std::string& attribute, float radius) {
  const std::vector<float> radii = particle_radii(particles, radius, "particlefield");
  int components = 1;
  const std::vector<float> values = attribute_values(particles, attribute, components);
  return leaf_field(std::make_shared<ParticleField>(particles.positions, radii, values, components, attribute));
}

double particle_mass(const ParticleSet& particles, const std::string& attribute, float radius) {
  const std::vector<float> radii = particle_radii(particles, radius, "particlemass");
  int components = 1;
  const std::vector<float> values = attribute_values(particles, attribute, components);
  if (components != 1) throw Error("particlemass: attribute '" + attribute + "' is a vector");
  double mass = 0;
  for (size_t i = 0; i < radii.size(); ++i) mass += double(values[i]) * kernel_volume(radii[i]);
  return mass;
}

}  // namespace felt
