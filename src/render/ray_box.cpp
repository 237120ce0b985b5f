// The slab method in the box's own frame.
#include "render/ray_box.h"

#include <algorithm>
#include <cmath>

namespace felt {

bool intersect(const Domain& box, const Ray& ray, float& t0, float& t1) {
  const Vec3 o = box.to_local(ray.origin);
  const Vec3 d = ray.direction * box.rotation();
  float lo = 0, hi = 1e30f;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-12f) {
      // Parallel to a face: inside if between the faces, with a little slack so a point
      // on a face (a march sample at the entry, say) counts as inside.
      const float slack = 1e-5f * box.lengths()[a];
      if (o[a] < -slack || o[a] > box.lengths()[a] + slack) return false;
      continue;
    }
    float ta = (0 - o[a]) / d[a], tb = (box.lengths()[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    lo = std::max(lo, ta);
    hi = std::min(hi, tb);
  }
  t0 = lo;
  t1 = hi;
  return hi > lo;
}

}  // namespace felt
