// The render bounds cut into zones, each with the bounds of the density over it
// (field/region_bounds.h; docs/engine.md#regions-of-space). A zone is
// empty when the density is <= 0 (or NaN, which the march also reads as 0) everywhere in
// it: marches skip the steps that lie wholly in empty zones. A zone is constant when its
// bound is one value: the march takes that value for the points inside it instead of
// evaluating the density. A skipped step would have added nothing, and a constant
// zone's value is the bit the evaluator would return, so images are bit-identical with
// and without either; only the work changes. A zone whose bounds decide some of the
// tape's branches has its own pruned tape (field/prune.h; same bits there). Each
// zone's upper bound is a majorant of the density over it, the one a path tracer's
// delta tracking needs.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "field/region_bounds.h"
#include "field/tape.h"
#include "math/domain.h"

namespace felt {

// For each zone of an nx * ny * nz grid (x fastest), the Chebyshev distance in zones to
// the nearest occupied one: 0 if occupied, 255 if none is within 254 (or none exists).
std::vector<uint8_t> chessboard_distances(const std::vector<uint8_t>& occupied, int64_t nx, int64_t ny, int64_t nz);

class EmptySpace {
 public:
  // A part [begin, end] of a ray (in its parameter t) that crosses occupied zones.
  struct Span {
    float begin, end;
    bool special = false;  // it crosses only constant or pruned zones: look its points up
  };

  // Zones of about `zone_length` (at most `most_per_axis` per axis, 64 unless asked, and
  // coarser for a long tape, so that classifying stays cheap), classified in parallel.
  EmptySpace(const Tape& density, const Domain& bounds, float zone_length, int64_t most_per_axis = 64);

  // Appends to `out` the sorted spans of o + t d, t in [t0, t1], that cross occupied
  // zones, each widened a little against rounding (so neighbours may overlap by that);
  // runs of special zones (constant, or with a pruned tape) are spans of their own.
  void occupied(const Vec3& o, const Vec3& d, float t0, float t1, std::vector<Span>& out) const;

  // Whether an occupied zone lies within `radius` of p. Points farther than `radius`
  // outside the bounds have no occupied zone near them.
  bool occupied_near(const Vec3& p, float radius) const;

  // The density's bound over the zone holding p, or null when p is outside the bounds.
  // Its upper end is a majorant of the density over the whole zone.
  const Bound* zone_at(const Vec3& p, int64_t* zone) const;
  // What the density at p needs, when p lies in a special zone (inside its padded box,
  // which the check compares exactly): kConstant with *value its value, or the index in
  // tapes() of the zone's pruned tape. Else kFullTape.
  static constexpr uint32_t kFullTape = 0, kConstant = ~0u;
  uint32_t special_at(const Vec3& p, float* value) const;
  bool constant_at(const Vec3& p, float* value) const { return special_at(p, value) == kConstant; }
  // The tapes special_at names: the full tape first.
  const std::vector<const Tape*>& tapes() const { return tapes_; }
  const std::vector<Bound>& zone_bounds() const { return bounds_of_zones_; }
  const int64_t* zones() const { return zones_; }

  double empty_fraction() const { return empty_fraction_; }

 private:
  struct SpecialZone {
    WorldBox box;
    float value;    // for a constant zone
    uint32_t tape;  // kConstant, or its index in tapes_
  };
  bool is_occupied(int64_t i, int64_t j, int64_t k) const {
    return occupied_[size_t((k * zones_[1] + j) * zones_[0] + i)] != 0;
  }

  Domain bounds_;
  int64_t zones_[3];                    // zones along each axis
  Vec3 zone_;                           // zone lengths along the bounds' axes
  Domain::Affine to_zone_;              // world -> zone coordinates (zone i spans [i, i + 1])
  std::vector<Bound> bounds_of_zones_;  // x fastest
  std::vector<uint8_t> occupied_;
  std::vector<int32_t> special_;  // per zone, its index in special_zones_, or -1
  std::vector<SpecialZone> special_zones_;
  std::unique_ptr<PrunedTapes> pruned_;
  std::vector<const Tape*> tapes_;
  // Chebyshev distance, in zones, to the nearest occupied zone (0: occupied): rays
  // jump across the empty cube it guarantees instead of stepping zone by zone.
  std::vector<uint8_t> distance_;
  double empty_fraction_ = 0;
};

}  // namespace felt
