// Ray / oriented-box intersection: where a march starts and ends.
#pragma once

#include "math/domain.h"
#include "render/camera.h"

namespace felt {

// The ray's parameter interval [t0, t1] inside an oriented box, t0 >= 0; false if it
// misses. A ray parallel to a face counts as inside when it lies on the face (within a
// hundred-thousandth of the box), so a march sample at the entry stays inside.
bool intersect(const Domain& box, const Ray& ray, float& t0, float& t1);

}  // namespace felt
