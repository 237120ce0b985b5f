// Dilated zone majorants and the 3D DDA that reads them along a ray.
#include "render/majorants.h"

#include <algorithm>
#include <cmath>

#include "render/ray_box.h"
#include "util/error.h"

namespace felt {

Majorants::Majorants(const EmptySpace& zones, const Domain& bounds, float kappa) : bounds_(bounds) {
  const Vec3 L = bounds.lengths();
  for (int a = 0; a < 3; ++a) {
    zones_[a] = zones.zones()[a];
    zone_[a] = L[a] / float(zones_[a]);  // EmptySpace's own zone lengths
  }
  const std::vector<Bound>& b = zones.zone_bounds();
  const int64_t nx = zones_[0], ny = zones_[1], nz = zones_[2];
  // The upper bound per zone (0 below zero: the march and the trackers read a negative
  // or NaN density as 0), then the largest over each zone's neighbourhood.
  std::vector<float> hi(b.size());
  for (size_t z = 0; z < b.size(); ++z) {
    if (std::isinf(b[z].v.hi) || std::isnan(b[z].v.hi))
      throw Error(
          "render: integrator \"volpath\" needs a finite bound of the density over every part of the bounds, and "
          "interval arithmetic finds none for this density somewhere (a division by something that may be 0, a "
          "log of something that may be 0, an unbounded pow); clamp it (min(density, D)) or use the march");
    hi[z] = std::max(b[z].v.hi, 0.0f);
  }
  zone_of_.assign(b.size(), Zone{0.0f, -1.0f});
  for (int64_t k = 0; k < nz; ++k)
    for (int64_t j = 0; j < ny; ++j)
      for (int64_t i = 0; i < nx; ++i) {
        float m = 0;
        const Bound& own = b[size_t((k * ny + j) * nx + i)];
        bool exact = is_constant(own);
        for (int64_t c = std::max<int64_t>(k - 1, 0); c <= std::min(k + 1, nz - 1); ++c)
          for (int64_t r = std::max<int64_t>(j - 1, 0); r <= std::min(j + 1, ny - 1); ++r)
            for (int64_t q = std::max<int64_t>(i - 1, 0); q <= std::min(i + 1, nx - 1); ++q) {
              const Bound& nb = b[size_t((c * ny + r) * nx + q)];
              m = std::max(m, hi[size_t((c * ny + r) * nx + q)]);
              exact = exact && is_constant(nb) && nb.v.lo == own.v.lo;
            }
        Zone& zone = zone_of_[size_t((k * ny + j) * nx + i)];
        // The extinction a tracker computes from that density, bit for bit.
        if (exact) zone.exact = kappa * std::max(0.0f, own.v.lo);
        // A zone of majorant 0 has extinction 0, whatever its neighbours' bounds.
        if (m <= 0) zone.exact = 0;
        // Rounded up: kappa * m in float may round below the product.
        zone.majorant = m > 0 ? std::nextafter(kappa * m, INFINITY) : 0.0f;
        largest_ = std::max(largest_, zone.majorant);
      }
  if (std::isinf(largest_))
    throw Error("render: kappa times the density's bound overflows a float somewhere in the bounds");
}

bool Majorants::Walk::begin(const Majorants& m, const Vec3& o, const Vec3& d, float t0, float t1) {
  m_ = &m;
  done_ = true;
  rest_ = false;
  start_ = t0;
  float ta, tb;
  if (!intersect(m.bounds_, {o, d}, ta, tb)) return false;
  const float s0 = std::max(t0, ta);
  s1_ = std::min(t1, tb);
  if (!(s1_ > s0)) return false;
  start_ = t_ = s0;
  done_ = false;
  // Zone coordinates q(t) = qo + t qd, as EmptySpace's.
  const Vec3 lo = m.bounds_.to_local(o), ld = d * m.bounds_.rotation();
  dda_.begin(Vec3(lo.x / m.zone_.x, lo.y / m.zone_.y, lo.z / m.zone_.z),
             Vec3(ld.x / m.zone_.x, ld.y / m.zone_.y, ld.z / m.zone_.z), s0, m.zones_);
  index_ = int64_t(dda_.zone(m.zones_));
  const int64_t along[3] = {1, m.zones_[0], m.zones_[0] * m.zones_[1]};
  for (int a = 0; a < 3; ++a) stride_[a] = dda_.step[a] * along[a];
  return true;
}

bool Majorants::Walk::next(float* end, float* mu, float* exact) {
  if (done_) return false;
  if (rest_) {  // left the zones early (rounding): the rest of the ray gets the largest
    done_ = true;
    *end = s1_;
    *mu = m_->largest_;
    *exact = -1;
    return true;
  }
  const int64_t* n = m_->zones_;
  const Zone* zones = m_->zone_of_.data();
  const Zone run = zones[index_];
  // Along the zones while the majorant (and exactness) stay the same, in locals (the
  // outputs may alias the zones for all the compiler knows). (Jumping across cubes of
  // empty zones, as the march does, and across cubes of zones of one value, were
  // measured: no faster, docs/benchmarks.md.)
  for (;;) {
    const int a = dda_.axis();
    const float exit = std::min(std::max(dda_.next[a], t_), s1_);
    t_ = exit;
    if (exit >= s1_) {
      done_ = true;
      break;
    }
    dda_.cell[a] += dda_.step[a];
    dda_.next[a] += dda_.delta[a];
    if (dda_.cell[a] < 0 || dda_.cell[a] >= n[a]) {
      rest_ = true;
      break;
    }
    index_ += stride_[a];
    const Zone& next = zones[index_];
    if (next.majorant != run.majorant || next.exact != run.exact) break;
  }
  *end = t_;
  *mu = run.majorant;
  *exact = run.exact;
  return true;
}

}  // namespace felt
