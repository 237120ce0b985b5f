// Rotation vectors (axis * angle, radians) to and from rotation matrices.
#pragma once

#include "math/mat3.h"

namespace felt {

// Rodrigues' formula. The zero vector is the identity.
Mat3 rotation_matrix(const Vec3& rotation_vector);

// The inverse map (matrix logarithm); angles in [0, pi]. `r` must be a rotation.
Vec3 rotation_vector(const Mat3& r);

}  // namespace felt
