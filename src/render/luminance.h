// The luminance of linear Rec. 709 RGB: what the sky's sampling, the adaptive sampler's
// noise and the denoiser's weights judge colours by.
#pragma once

#include "math/vec3.h"

namespace felt {

inline float luminance(const Vec3& c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

}  // namespace felt
