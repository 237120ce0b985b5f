// Noise as fields: the leaves, the fractal sum of eq. 3.6 and the noisy velocity of
// eq. 3.9. All are ordinary graphs, so their gradients are exact.
#pragma once

#include <cstdint>

#include "field/field.h"
#include "noise/noise_source.h"

namespace felt {

Field noise_field(NoiseKind kind, uint32_t seed = 0);
inline Field perlin(uint32_t seed = 0) { return noise_field(NoiseKind::Perlin, seed); }
inline Field worley(uint32_t seed = 0) { return noise_field(NoiseKind::Worley, seed); }

// FS(x) = sum_{i=0}^{octaves-1} rough^i PN(x freq fjump^i)   (eq. 3.6)
// A fractional `octaves` adds its fraction of the next term, so detail fades in
// continuously as octaves grows. Throws felt::Error for negative or huge octaves.
Field fractal_sum(const Field& noise, float octaves, float freq, float fjump, float rough);

// u(x) = (PN(x), PN(x + dx1), PN(x + dx2))   (eq. 3.9)
Field noisy_velocity(const Field& noise, const Vec3& dx1, const Vec3& dx2);

}  // namespace felt
