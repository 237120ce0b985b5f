// Zone classification by interval bounds, and a 3D DDA over the zones along rays.
#include "render/empty_space.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "field/region_bounds.h"
#include "render/ray_box.h"
#include "render/zone_dda.h"

namespace felt {

EmptySpace::EmptySpace(const Tape& density, const Domain& bounds, float zone_length, int64_t most_per_axis)
    : bounds_(bounds) {
  const Vec3 L = bounds.lengths();
  // Classifying costs one interval evaluation of the whole tape per zone: a long tape
  // (a deep advection chain) gets coarser zones, so that stays under ~5e7 instructions
  // (~8 times that where more than 64 zones a side are asked for: a choice made for it).
  const double cube = double(most_per_axis) * double(most_per_axis) * double(most_per_axis);
  const double budget = most_per_axis > 64 ? 4e8 : 5e7;
  const double most_zones = std::clamp(budget / double(std::max<size_t>(density.code.size(), 1)), 1.0, cube);
  const double shrink = std::max(
      1.0, std::cbrt(double(L.x / zone_length) * double(L.y / zone_length) * double(L.z / zone_length) / most_zones));
  std::array<int64_t, 3> zones{};
  for (int a = 0; a < 3; ++a) {
    zones_[a] = zones[size_t(a)] =
        std::clamp<int64_t>(int64_t(std::ceil(double(L[a] / zone_length) / shrink)), 1, most_per_axis);
    zone_[a] = L[a] / float(zones_[a]);
  }
  const Domain lattice = Domain::with_cells(bounds.origin(), L, bounds.orientation(), zones);
  // Zone coordinates (a zone's centre at i + 1/2): the lattice's index map, shifted.
  to_zone_ = lattice.world_to_index();
  for (int a = 0; a < 3; ++a) to_zone_.b[a] += 0.5f;
  const int64_t total = zones_[0] * zones_[1] * zones_[2];
  bounds_of_zones_.assign(size_t(total), Bound{Interval::everything(), true});
  // Groups of 4^3 zones first: a group proven empty or constant decides all its zones
  // with one evaluation (bounds over a box hold over every box inside it), so loose
  // bounds around a small cloud cost a few hundred evaluations, not one per zone.
  const RegionBounds regions(density, lattice, Sites::WholeCells);
  if (pruning_enabled()) pruned_ = std::make_unique<PrunedTapes>();
  std::vector<const Tape*> zone_tape(size_t(total), &density);
  regions.subdivide(
      4, 1,
      [&](const RegionBounds::Region& region) {
        const CellRange& r = region.cells;
        const Bound* b = region.bounds;
        if (!(b->v.hi <= 0) && !is_constant(*b) && !r.single()) return RegionBounds::Next::Split;
        // Only an occupied zone that is not constant is evaluated, so needs a tape; and a
        // zone's own tape splits the march's batches by zone, which pays only where it is
        // much shorter (a quarter, measured on the CSG and bunny scenes).
        const Tape* tape = b->v.hi > 0 && !is_constant(*b) ? region.tape() : &density;
        if (tape->code.size() * 4 > density.code.size()) tape = &density;
        for (int64_t k = r.lo[2]; k < r.hi[2]; ++k)
          for (int64_t j = r.lo[1]; j < r.hi[1]; ++j)
            for (int64_t i = r.lo[0]; i < r.hi[0]; ++i) {
              const size_t z = size_t((k * zones_[1] + j) * zones_[0] + i);
              bounds_of_zones_[z] = *b;
              zone_tape[z] = tape;
            }
        return RegionBounds::Next::Done;
      },
      pruned_.get());
  occupied_.resize(size_t(total));
  special_.assign(size_t(total), -1);
  tapes_.assign(1, &density);
  std::unordered_map<const Tape*, uint32_t> tape_index{{&density, kFullTape}};
  int64_t empty = 0;
  for (int64_t z = 0; z < total; ++z) {
    const Bound& b = bounds_of_zones_[size_t(z)];
    // NaN reads as 0 in the march, so only a positive density occupies a zone.
    occupied_[size_t(z)] = !(b.v.hi <= 0);
    empty += !occupied_[size_t(z)];
    if (!occupied_[size_t(z)]) continue;
    uint32_t tape = kConstant;
    if (!is_constant(b)) {
      const auto [it, added] = tape_index.emplace(zone_tape[size_t(z)], uint32_t(tapes_.size()));
      if (added) tapes_.push_back(it->first);
      tape = it->second;
      if (tape == kFullTape) continue;
    }
    const int64_t i = z % zones_[0], j = z / zones_[0] % zones_[1], k = z / (zones_[0] * zones_[1]);
    special_[size_t(z)] = int32_t(special_zones_.size());
    special_zones_.push_back({regions.box({{i, j, k}, {i + 1, j + 1, k + 1}}), b.v.lo, tape});
  }
  empty_fraction_ = double(empty) / double(total);
  distance_ = chessboard_distances(occupied_, zones_[0], zones_[1], zones_[2]);
}

const Bound* EmptySpace::zone_at(const Vec3& p, int64_t* zone) const {
  int64_t c[3];
  for (int a = 0; a < 3; ++a) {
    const float* row = to_zone_.a.m[a];
    const float q = row[0] * p.x + row[1] * p.y + row[2] * p.z + to_zone_.b[a];
    if (!(q >= 0 && q < float(zones_[a]))) return nullptr;  // outside the bounds (or NaN)
    c[a] = int64_t(q);                                      // floor, as q >= 0
  }
  *zone = (c[2] * zones_[1] + c[1]) * zones_[0] + c[0];
  return &bounds_of_zones_[size_t(*zone)];
}

uint32_t EmptySpace::special_at(const Vec3& p, float* value) const {
  int64_t z;
  if (special_zones_.empty() || !zone_at(p, &z) || special_[size_t(z)] < 0) return kFullTape;
  // The lookup rounds: the zone's bound, and its tape, hold for p only inside its box.
  const SpecialZone& c = special_zones_[size_t(special_[size_t(z)])];
  if (!c.box.contains(p)) return kFullTape;
  *value = c.value;
  return c.tape;
}

// The chessboard (26-neighbour, Chebyshev) distance transform in two raster passes: a
// forward pass takes each zone's 13 neighbours already visited, a backward pass the
// other 13. With unit steps the two passes are exact for this metric.
std::vector<uint8_t> chessboard_distances(const std::vector<uint8_t>& occupied, int64_t nx, int64_t ny, int64_t nz) {
  // On a grid padded by one far zone on every side, so no neighbour is out of range.
  const int64_t px = nx + 2, py = ny + 2, pz = nz + 2;
  std::vector<uint8_t> d(size_t(px * py * pz), 255);
  for (int64_t k = 0; k < nz; ++k)
    for (int64_t j = 0; j < ny; ++j)
      for (int64_t i = 0; i < nx; ++i)
        if (occupied[size_t((k * ny + j) * nx + i)]) d[size_t(((k + 1) * py + j + 1) * px + i + 1)] = 0;
  // The 13 neighbours before a zone in raster order (the previous plane, the previous
  // row of this plane, the previous zone of this row), as offsets.
  int64_t before[13];
  int m = 0;
  for (int dk = -1; dk <= 0; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        if (dk < 0 || dj < 0 || (dj == 0 && di < 0)) before[m++] = (dk * py + dj) * px + di;
  auto pass = [&](int64_t dir) {
    const int64_t first = ((dir > 0 ? 1 : nz) * py + (dir > 0 ? 1 : ny)) * px + (dir > 0 ? 1 : nx);
    for (int64_t k = 0; k < nz; ++k)
      for (int64_t j = 0; j < ny; ++j) {
        int64_t at = first + dir * ((k * py + j) * px);
        for (int64_t i = 0; i < nx; ++i, at += dir) {
          int best = d[size_t(at)];
          if (best == 0) continue;
          for (const int64_t o : before) best = std::min(best, d[size_t(at + dir * o)] + 1);
          d[size_t(at)] = uint8_t(std::min(best, 255));
        }
      }
  };
  pass(1);
  pass(-1);
  std::vector<uint8_t> out(occupied.size());
  for (int64_t k = 0; k < nz; ++k)
    for (int64_t j = 0; j < ny; ++j)
      for (int64_t i = 0; i < nx; ++i)
        out[size_t((k * ny + j) * nx + i)] = d[size_t(((k + 1) * py + j + 1) * px + i + 1)];
  return out;
}

void EmptySpace::occupied(const Vec3& o, const Vec3& d, float t0, float t1, std::vector<Span>& out) const {
  if (!(t1 >= t0)) return;
  const size_t first = out.size();
  // Spans are widened by a thousandth of the smallest zone, in t.
  const float speed = std::max(length(d), 1e-30f);
  const float pad = 1e-3f * std::min({zone_.x, zone_.y, zone_.z}) / speed;
  auto add = [&](float b, float e, bool special = false) {
    if (out.size() > first && b - pad <= out.back().end && out.back().special == special)
      out.back().end = std::max(out.back().end, e + pad);
    else out.push_back({b - pad, e + pad, special});
  };
  // Outside the bounds nothing is known: those parts of the ray count as occupied.
  float ta, tb;
  if (!intersect(bounds_, {o, d}, ta, tb) || tb < t0 || ta > t1) {
    add(t0, t1);
    return;
  }
  if (t0 < ta) add(t0, ta);
  const float s0 = std::max(t0, ta), s1 = std::min(t1, tb);
  // A 3D DDA over the zones, in zone coordinates q(t) = qo + t qd.
  const Vec3 lo = bounds_.to_local(o), ld = d * bounds_.rotation();
  ZoneDda dda;
  dda.begin(Vec3(lo.x / zone_.x, lo.y / zone_.y, lo.z / zone_.z), Vec3(ld.x / zone_.x, ld.y / zone_.y, ld.z / zone_.z),
            s0, zones_);
  float t = s0;
  for (;;) {
    const uint8_t far = distance_[dda.zone(zones_)];
    if (far >= 2) {
      // Every zone within far - 1 of this one is empty: cross that cube in one jump,
      // leaving it through the face the ray meets first.
      const ZoneDda::Jump jump = dda.jump(far - 1, t, s1, zones_);
      if (jump == ZoneDda::Jump::Done) break;
      if (jump == ZoneDda::Jump::Left) {
        add(t, s1);  // left the zones early (rounding): the rest counts as occupied
        break;
      }
      continue;
    }
    const int a = dda.axis();
    const float exit = std::min(std::max(dda.next[a], t), s1);
    if (far == 0) add(t, exit, special_[dda.zone(zones_)] >= 0);
    if (exit >= s1) break;
    t = exit;
    dda.cell[a] += dda.step[a];
    if (dda.cell[a] < 0 || dda.cell[a] >= zones_[a]) {
      add(t, s1);  // left the zones early (rounding): the rest counts as occupied
      break;
    }
    dda.next[a] += dda.delta[a];
  }
  if (t1 > tb) add(tb, t1);
}

bool EmptySpace::occupied_near(const Vec3& p, float radius) const {
  // The box of half-size `radius` around p, in the bounds' frame (a rotation keeps it a
  // box of the same size), in zone indices.
  const Vec3 q = bounds_.to_local(p);
  int64_t lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const float l = std::floor((q[a] - radius) / zone_[a]), h = std::floor((q[a] + radius) / zone_[a]);
    if (!(h >= 0 && l < float(zones_[a]))) return false;  // wholly outside the bounds (or NaN)
    lo[a] = l < 0 ? 0 : int64_t(l);
    hi[a] = h >= float(zones_[a]) ? zones_[a] - 1 : int64_t(h);
  }
  for (int64_t k = lo[2]; k <= hi[2]; ++k)
    for (int64_t j = lo[1]; j <= hi[1]; ++j)
      for (int64_t i = lo[0]; i <= hi[0]; ++i)
        if (is_occupied(i, j, k)) return true;
  return false;
}

}  // namespace felt
