// Builders of noise fields.
#include "noise/noise_fields.h"

#include <cmath>

#include "util/error.h"

namespace felt {

Field noise_field(NoiseKind kind, uint32_t seed) { return leaf_field(NoiseSource::get(kind, seed)); }

Field fractal_sum(const Field& noise, float octaves, float freq, float fjump, float rough) {
  if (!noise.valid() || noise.type() != FieldType::Scalar) throw Error("fractal_sum needs a scalarfield noise");
  if (!(octaves >= 0) || octaves > 64)
    throw Error("fractal_sum octaves must be between 0 and 64, got " + std::to_string(octaves));
  const int whole = int(std::floor(octaves));
  const float fraction = octaves - float(whole);
  Field sum = zero(FieldType::Scalar);
  float f = freq, amp = 1;
  for (int i = 0; i <= whole; ++i) {
    const float weight = i < whole ? amp : amp * fraction;
    if (weight != 0) sum = sum + Field(weight) * compose(noise, identity() * Field(f));
    f *= fjump;
    amp *= rough;
  }
  return sum;
}

Field noisy_velocity(const Field& noise, const Vec3& dx1, const Vec3& dx2) {
  if (!noise.valid() || noise.type() != FieldType::Scalar) throw Error("noisy_velocity needs a scalarfield noise");
  const Field x = identity();
  return make_vector(noise, compose(noise, x + Field(dx1)), compose(noise, x + Field(dx2)));
}

}  // namespace felt
