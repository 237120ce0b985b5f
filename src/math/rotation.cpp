// Rotation vector <-> matrix conversions, in double precision for round-trip accuracy.
#include "math/rotation.h"

#include <algorithm>
#include <cmath>

namespace felt {

Mat3 rotation_matrix(const Vec3& rv) {
  const double x = rv.x, y = rv.y, z = rv.z;
  const double angle = std::sqrt(x * x + y * y + z * z);
  if (angle == 0) return Mat3::identity();
  const double kx = x / angle, ky = y / angle, kz = z / angle;
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  Mat3 r;
  r.m[0][0] = float(t * kx * kx + c);
  r.m[0][1] = float(t * kx * ky - s * kz);
  r.m[0][2] = float(t * kx * kz + s * ky);
  r.m[1][0] = float(t * kx * ky + s * kz);
  r.m[1][1] = float(t * ky * ky + c);
  r.m[1][2] = float(t * ky * kz - s * kx);
  r.m[2][0] = float(t * kx * kz - s * ky);
  r.m[2][1] = float(t * ky * kz + s * kx);
  r.m[2][2] = float(t * kz * kz + c);
  return r;
}

Vec3 rotation_vector(const Mat3& r) {
  const double tr = double(r.m[0][0]) + r.m[1][1] + r.m[2][2];
  const double cos_angle = std::clamp((tr - 1) / 2, -1.0, 1.0);
  const double angle = std::acos(cos_angle);
  const double wx = double(r.m[2][1]) - r.m[1][2];
  const double wy = double(r.m[0][2]) - r.m[2][0];
  const double wz = double(r.m[1][0]) - r.m[0][1];
  if (angle < 1e-6) return {float(wx / 2), float(wy / 2), float(wz / 2)};
  if (angle < 3.14159 - 1e-3) {
    const double k = angle / (2 * std::sin(angle));
    return {float(wx * k), float(wy * k), float(wz * k)};
  }
  // Near pi the antisymmetric part vanishes: read the axis off the symmetric part,
  // R = 2 k k^T - 1, from its largest diagonal entry for stability.
  int i = 0;
  if (r.m[1][1] > r.m[i][i]) i = 1;
  if (r.m[2][2] > r.m[i][i]) i = 2;
  double k[3];
  k[i] = std::sqrt(std::max(0.0, (double(r.m[i][i]) + 1) / 2));
  for (int j = 0; j < 3; ++j)
    if (j != i) k[j] = (double(r.m[i][j]) + r.m[j][i]) / (4 * k[i]);
  // Resolve the sign of the axis from the (small) antisymmetric part.
  const double w[3] = {wx, wy, wz};
  if (k[0] * w[0] + k[1] * w[1] + k[2] * w[2] < 0)
    for (double& v : k) v = -v;
  return {float(k[0] * angle), float(k[1] * angle), float(k[2] * angle)};
}

}  // namespace felt
