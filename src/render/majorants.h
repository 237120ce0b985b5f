// Piecewise-constant majorants of the extinction along rays, for delta and ratio
// tracking (render/volpath.h): kappa times the interval upper bound of the density over
// each zone of render/empty_space.h (docs/engine.md#regions-of-space), taken over the
// zone and its 26 neighbours. A zone's bound holds at every point of its padded box; a
// point that a ray's float arithmetic puts a little across a zone's face lies in a
// neighbour, whose bound the dilation includes, so the majorant is never below the
// extinction at any point a tracker samples (the renderer counts it: RenderStats).
#pragma once

#include <cstdint>
#include <vector>

#include "math/domain.h"
#include "render/empty_space.h"
#include "render/zone_dda.h"

namespace felt {

class Majorants {
 public:
  // Throws felt::Error where a zone's bound is infinite (a density interval arithmetic
  // cannot bound, such as 1 / x near 0): no tracker can be unbiased there.
  Majorants(const EmptySpace& zones, const Domain& bounds, float kappa);

  // A walk along o + t d, t in [t0, t1] inside the bounds, zone by zone (a 3D DDA),
  // made as a tracker needs it: most scattered rays collide within a few zones.
  class Walk {
   public:
    // From the ray's entry into the bounds (`start()`); false if it misses them.
    bool begin(const Majorants& m, const Vec3& o, const Vec3& d, float t0, float t1);
    float start() const { return start_; }
    // The next run of zones of one majorant: it ends at *end and has majorant *mu (0:
    // empty, to be crossed without sampling), and *exact is the extinction itself
    // where the run's zones and their neighbours all hold one constant density (so
    // transmittance across it is exp(-exact * length)), else -1. False when the walk
    // has left the bounds.
    bool next(float* end, float* mu, float* exact);

   private:
    const Majorants* m_ = nullptr;
    ZoneDda dda_;
    int64_t index_ = 0;    // the zone the walk is in, x fastest
    int64_t stride_[3]{};  // what a step along each axis adds to it
    float t_ = 0, s1_ = 0, start_ = 0;
    bool done_ = true, rest_ = false;  // rest_: rounding left the zones early
  };

 private:
  // Per zone, x fastest, side by side so that a step of a walk reads one place: kappa
  // times the dilated upper bound, and the extinction where the zone and its neighbours
  // are one constant (else -1).
  struct Zone {
    float majorant, exact;
  };
  Domain bounds_;
  int64_t zones_[3];
  Vec3 zone_;  // zone lengths along the bounds' axes
  std::vector<Zone> zone_of_;
  float largest_ = 0;
};

}  // namespace felt
