// Empty-space skipping (docs/rendering.md): the render bounds cut into zones, each marked empty
// when the interval evaluator proves the density <= 0 (or NaN, which the march also
// reads as 0) everywhere in it. Marches then skip the steps that lie wholly in empty
// zones. A skipped step would have added nothing, so images are bit-identical with
// and without skipping; only the work changes.
#pragma once

#include <cstdint>
#include <vector>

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
  };

  // Zones of about `zone_length` (at most 64 per axis, and coarser for a long tape, so
  // that classifying stays cheap), classified in parallel.
  EmptySpace(const Tape& density, const Domain& bounds, float zone_length);

  // Appends to `out` the sorted, disjoint spans of o + t d, t in [t0, t1], that cross
  // occupied zones, each widened a little against rounding.
  void occupied(const Vec3& o, const Vec3& d, float t0, float t1, std::vector<Span>& out) const;

  // Whether an occupied zone lies within `radius` of p. Points farther than `radius`
  // outside the bounds have no occupied zone near them.
  bool occupied_near(const Vec3& p, float radius) const;

  double empty_fraction() const { return empty_fraction_; }

 private:
  bool is_occupied(int64_t i, int64_t j, int64_t k) const {
    return occupied_[size_t((k * zones_[1] + j) * zones_[0] + i)] != 0;
  }

  Domain bounds_;
  int64_t zones_[3];  // zones along each axis
  Vec3 zone_;         // zone lengths along the bounds' axes
  std::vector<uint8_t> occupied_;
  // Chebyshev distance, in zones, to the nearest occupied zone (0: occupied): rays
  // jump across the empty cube it guarantees instead of stepping zone by zone.
  std::vector<uint8_t> distance_;
  double empty_fraction_ = 0;
};

}  // namespace felt
