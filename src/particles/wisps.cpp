// Wisp children: counter-based random numbers, Perlin fractal sums, fixed-point splats.
#include "particles/wisps.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "math/hash_rng.h"
#include "noise/noise_source.h"
#include "noise/perlin.h"
#include "util/error.h"
#include "util/memory_limit.h"
#include "util/parallel.h"
#include "util/progress.h"

namespace felt {

namespace {

using Perm = std::array<uint8_t, 512>;

// FS(x) = sum_k rough^k PN(x freq fjump^k), the fraction of `octaves` fading in the last
// term: the value-only form of noise/noise_fields.h's fractal_sum (eq. 3.6).
float fractal(const Perm& perm, const WispParams& p, float x, float y, float z) {
  const int whole = int(p.octaves);
  const float fraction = p.octaves - float(whole);
  float sum = 0, f = p.freq, amp = 1;
  for (int k = 0; k <= whole; ++k) {
    const float w = k < whole ? amp : amp * fraction;
    if (w != 0) sum += w * perlin_noise(perm, x * f, y * f, z * f);
    f *= p.fjump;
    amp *= p.rough;
  }
  return sum;
}

// A noise offset per guide and use, in [0, 16)^3: distinct guides see distinct noise.
Vec3 offset(uint32_t seed, uint32_t id, uint32_t use) {
  const uint32_t h = hash32(seed, id, 0x51f15e00U + use);
  return Vec3(unit_float(hash32(h, 1)), unit_float(hash32(h, 2)), unit_float(hash32(h, 3))) * 16.0f;
}

Vec3 uniform_direction(float u1, float u2) {
  const float z = 1 - 2 * u1, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 6.2831853f * u2;
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// A unit vector at angle acos(c) from d, in the direction phi around it (Duff et al.'s
// branchless orthonormal basis).
Vec3 step_from(const Vec3& d, float c, float phi) {
  const float sign = std::copysign(1.0f, d.z), a = -1 / (sign + d.z), b = d.x * d.y * a;
  const Vec3 t1(1 + sign * d.x * d.x * a, sign * b, -sign * d.x), t2(b, sign + d.y * d.y * a, -d.y);
  const float s = std::sqrt(std::max(0.0f, 1 - c * c));
  return normalize(d * c + (t1 * std::cos(phi) + t2 * std::sin(phi)) * s);
}

}  // namespace

void WispParams::validate() const {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw Error("wisps: " + what);
  };
  need(children >= 0 && children <= (int64_t(1) << 40), "numchildren must be between 0 and 2^40");
  need(octaves >= 0 && octaves <= 16, "octaves must be between 0 and 16");
  need(std::isfinite(freq) && freq > 0, "freq must be positive");
  need(std::isfinite(fjump) && fjump > 0, "fjump must be positive");
  need(std::isfinite(rough) && rough >= 0, "rough must be >= 0");
  need(std::isfinite(clump) && clump > 0, "clump must be positive");
  need(std::isfinite(amplitude), "amplitude must be finite");
  need(std::isfinite(levy) && levy >= 0, "levy must be >= 0");
  need(std::isfinite(levyalpha) && levyalpha > 0, "levyalpha must be positive");
  need(corr >= 0 && corr <= 1, "corr must be between 0 and 1");
}

WispGenerator::WispGenerator(const ParticleSet& guides, const WispParams& params, float radius_fallback) : p_(params) {
  p_.validate();
  guides.validate();
  centre_ = guides.positions;
  radius_ = particle_radii(guides, radius_fallback, "wisps");
  density_ = guides.scalars.count("density") ? guides.scalars.at("density") : std::vector<float>(guides.count(), 1.0f);
  id_.resize(guides.count());
  const std::vector<float>* id = guides.scalars.count("id") ? &guides.scalars.at("id") : nullptr;
  for (size_t g = 0; g < guides.count(); ++g) {
    if (!std::isfinite(density_[g]))
      throw Error("wisps: guide " + std::to_string(g) + " has a density that is not finite");
    id_[g] = id ? uint32_t(int64_t(std::llround((*id)[g]))) : uint32_t(g);
  }
  perm_ = &NoiseSource::get(NoiseKind::Perlin, p_.seed)->permutation();
}

double WispGenerator::child_mass(size_t g) const {
  const double r = radius_[g];
  return p_.children > 0 ? double(density_[g]) * (4.0 / 3.0) * M_PI * r * r * r / double(p_.children) : 0.0;
}

void WispGenerator::sphere_points(size_t g, int64_t first, int64_t count, Vec3* direction, float* radial) const {
  FELT_ASSERT(count >= 0 && first / kWalkLength == (first + std::max<int64_t>(count, 1) - 1) / kWalkLength);
  const Perm& perm = *perm_;
  const uint32_t key = hash32(p_.seed, id_[g]);
  const Vec3 o1 = offset(p_.seed, id_[g], 1);
  const float inv_alpha = 1 / p_.levyalpha;
  // The walk replays from its start, so any range gives the same children.
  Vec3 d;
  for (int64_t i = first - first % kWalkLength; i < first + count; ++i) {
    const uint32_t h = hash32(key, uint32_t(uint64_t(i)), uint32_t(uint64_t(i) >> 32));
    const float u1 = unit_float(hash32(h, 1)), u2 = unit_float(hash32(h, 2));
    // cos of the step uniform on [2 corr - 1, 1]: mean corr; corr = 0 is a fresh uniform direction.
    d = (i % kWalkLength == 0 || p_.corr == 0) ? uniform_direction(u1, u2)
                                               : step_from(d, 1 - 2 * (1 - p_.corr) * u1, 6.2831853f * u2);
    if (i < first) continue;
    float r = 1 + fractal(perm, p_, d.x + o1.x, d.y + o1.y, d.z + o1.z);
    r = p_.clump == 1 ? std::fabs(r) : std::pow(std::fabs(r), p_.clump);
    if (p_.levy > 0) {
      const float u3 = 1 - unit_float(hash32(h, 3));  // (0, 1]
      r += p_.levy * (std::pow(u3, -inv_alpha) - 1);
    }
    direction[i - first] = d;
    radial[i - first] = r;
  }
}

void WispGenerator::children(size_t g, int64_t first, int64_t count, Vec3* out) const {
  const Perm& perm = *perm_;
  std::array<float, kWalkLength> radial;
  sphere_points(g, first, count, out, radial.data());
  const Vec3 c = centre_[g];
  const float R = radius_[g], inv_r = 1 / R, amp = p_.amplitude * R;
  const Vec3 oa = offset(p_.seed, id_[g], 2), ob = offset(p_.seed, id_[g], 3), oc = offset(p_.seed, id_[g], 4);
  for (int64_t i = 0; i < count; ++i) {
    Vec3 x = c + out[i] * (R * radial[size_t(i)]);
    if (amp != 0) {
      // Displacement by noise in space, in units of the guide's radius: a moving guide's
      // children flow through it.
      const Vec3 w = x * inv_r;
      x = x + Vec3(fractal(perm, p_, w.x + oa.x, w.y + oa.y, w.z + oa.z),
                   fractal(perm, p_, w.x + ob.x, w.y + ob.y, w.z + ob.z),
                   fractal(perm, p_, w.x + oc.x, w.y + oc.y, w.z + oc.z)) *
                  amp;
    }
    out[i] = x;
  }
}

// Children are splatted a chunk at a time, in two passes, so no two threads ever add
// to one cell and no atomics serialise the cache misses of random splats (which cost
// three quarters of the time when every child was added straight into the grid):
//  1. each walk of a chunk generates its children, in index coordinates, and counts
//     them per slab of two z-layers of cells;
//  2. they are gathered slab by slab (walks in order), and the even slabs, then the odd
//     ones, are splatted in parallel. A child's corners lie in z-layers k and k + 1, of
//     its slab or the next, so slabs of one parity share no cell.
// Sums are 64-bit fixed point, exact: the grid is the same for any thread count.
GridRef rasterize_wisps(const WispGenerator& wisps, const Domain& domain, WispStats* stats) {
  constexpr int64_t kChunkWalks = 1024;  // 4M children, 128 MB, in flight
  constexpr uint32_t kSkip = ~0u;
  struct Child {
    Vec3 u;          // index coordinates
    uint32_t guide;  // kSkip: wholly outside the domain
  };
  const int64_t cells = domain.cell_count();
  check_allocation(double(cells) * 12 + double(kChunkWalks * kWalkLength) * 2 * sizeof(Child),
                   "a wisp grid of " + domain.describe());
  const int64_t children = wisps.params().children, per_guide = (children + kWalkLength - 1) / kWalkLength;
  const int64_t walks = per_guide * int64_t(wisps.guides());
  // Fixed point: the heaviest child is 2^bits units, few enough that all the children
  // in one cell cannot overflow 63 bits.
  double heaviest = 0;
  for (size_t g = 0; g < wisps.guides(); ++g) heaviest = std::max(heaviest, std::fabs(wisps.child_mass(g)));
  const double total = double(children) * double(wisps.guides());
  const int bits = std::clamp(int(61 - std::ceil(std::log2(std::max(total, 2.0)))), 8, 30);
  const double unit = heaviest > 0 ? heaviest / std::ldexp(1.0, bits) : 1.0;
  std::vector<int64_t> mass(wisps.guides());
  for (size_t g = 0; g < mass.size(); ++g) mass[g] = std::llround(wisps.child_mass(g) / unit);

  const Domain::Affine to_index = domain.world_to_index();
  const int64_t nx = domain.cells()[0], ny = domain.cells()[1], nz = domain.cells()[2];
  const int64_t slabs = nz / 2 + 1;  // slab s: children whose lower layer k is 2s - 1 or 2s
  auto slab_of = [](float uz) { return (int64_t(std::floor(uz)) + 1) / 2; };
  std::vector<int64_t> sum(size_t(cells), 0);
  std::vector<Child> generated(size_t(kChunkWalks * kWalkLength)), sorted(generated.size());
  std::vector<uint32_t> counts(size_t(kChunkWalks * slabs)), start(counts.size()), slab_begin(size_t(slabs) + 1);
  std::vector<int64_t> clipped(static_cast<size_t>(kChunkWalks));
  int64_t clipped_total = 0;
  struct None {};
  PerThread<None> none;
  Progress progress("wisps", walks);
  auto walk_range = [&](int64_t b, int64_t& first) {
    first = (b % per_guide) * kWalkLength;
    return std::min(kWalkLength, children - first);
  };
  for (int64_t chunk = 0; chunk < walks; chunk += kChunkWalks) {
    const int64_t chunk_walks = std::min(kChunkWalks, walks - chunk);
    for_each_batch(
        chunk_walks, 1, none,
        [&](None&, int64_t cb, int64_t) {
          int64_t first = 0;
          const int64_t count = walk_range(chunk + cb, first);
          const uint32_t g = uint32_t((chunk + cb) / per_guide);
          Child* out = &generated[size_t(cb * kWalkLength)];
          std::array<Vec3, kWalkLength> x;
          wisps.children(g, first, count, x.data());
          uint32_t* n = &counts[size_t(cb * slabs)];
          std::fill(n, n + slabs, 0u);
          int64_t outside = 0;
          for (int64_t c = 0; c < count; ++c) {
            const Vec3 u = to_index.a * x[size_t(c)] + to_index.b;
            // Partly outside (a corner beyond the last cell centre) loses mass; wholly outside
            // (or not finite) has nothing to splat.
            outside += !(u.x >= 0 && u.y >= 0 && u.z >= 0 && u.x <= float(nx - 1) && u.y <= float(ny - 1) &&
                         u.z <= float(nz - 1));
            const bool some = u.x > -1 && u.y > -1 && u.z > -1 && u.x < float(nx) && u.y < float(ny) && u.z < float(nz);
            out[c] = Child{u, some ? g : kSkip};
            if (some) ++n[slab_of(u.z)];
          }
          clipped[size_t(cb)] = outside;
        },
        &progress);
    uint32_t at = 0;
    for (int64_t s = 0; s < slabs; ++s) {
      slab_begin[size_t(s)] = at;
      for (int64_t cb = 0; cb < chunk_walks; ++cb)
        start[size_t(cb * slabs + s)] = at, at += counts[size_t(cb * slabs + s)];
    }
    slab_begin[size_t(slabs)] = at;
    for_each_batch(chunk_walks, 1, none, [&](None&, int64_t cb, int64_t) {
      int64_t first = 0;
      const int64_t count = walk_range(chunk + cb, first);
      uint32_t* next = &start[size_t(cb * slabs)];
      for (int64_t c = 0; c < count; ++c) {
        const Child& ch = generated[size_t(cb * kWalkLength + c)];
        if (ch.guide != kSkip) sorted[next[slab_of(ch.u.z)]++] = ch;
      }
    });
    for (int parity = 0; parity < 2; ++parity)
      for_each_batch((slabs - parity + 1) / 2, 1, none, [&](None&, int64_t t, int64_t) {
        const int64_t s = 2 * t + parity;
        for (uint32_t c = slab_begin[size_t(s)]; c < slab_begin[size_t(s) + 1]; ++c) {
          const Child& ch = sorted[c];
          const float fx = std::floor(ch.u.x), fy = std::floor(ch.u.y), fz = std::floor(ch.u.z);
          const int64_t i = int64_t(fx), j = int64_t(fy), k = int64_t(fz), m = mass[ch.guide];
          const double tx = double(ch.u.x - fx), ty = double(ch.u.y - fy), tz = double(ch.u.z - fz);
          // Seven corners rounded, the eighth the rest: a child's mass is kept exactly.
          int64_t rest = m;
          for (int corner = 7; corner >= 0; --corner) {
            int64_t part = rest;
            if (corner > 0) {
              const double w =
                  ((corner & 1) ? tx : 1 - tx) * ((corner & 2) ? ty : 1 - ty) * ((corner & 4) ? tz : 1 - tz);
              rest -= (part = std::llround(double(m) * w));
            }
            const int64_t ci = i + (corner & 1), cj = j + ((corner >> 1) & 1), ck = k + ((corner >> 2) & 1);
            if (ci >= 0 && cj >= 0 && ck >= 0 && ci < nx && cj < ny && ck < nz)
              sum[size_t((ck * ny + cj) * nx + ci)] += part;
          }
        }
      });
    for (int64_t cb = 0; cb < chunk_walks; ++cb) clipped_total += clipped[size_t(cb)];
  }
  auto grid = std::make_shared<GridData>(domain, 1, 0.0f);
  float* out = grid->mutable_data();
  const Vec3 h = domain.cell_size();
  const double scale = unit / (double(h.x) * h.y * h.z);
  int64_t units = 0;
  for (int64_t c = 0; c < cells; ++c) out[c] = float(double(sum[size_t(c)]) * scale), units += sum[size_t(c)];
  if (stats) {
    stats->generated = children * int64_t(wisps.guides());
    stats->clipped = clipped_total;
    stats->rasterised = stats->generated - clipped_total;
    stats->mass = double(units) * unit;
  }
  return grid;
}

}  // namespace felt
