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
  // R = cos(a) I + (1 - cos(a)) k k^T + sin(a) [k]x: the antisymmetric part gives
  // 2 sin(a) k, the trace 1 + 2 cos(a). atan2 of the two is well conditioned at every
  // angle, unlike acos of the trace near 0 and pi.
  const double wx = double(r.m[2][1]) - r.m[1][2];
  const double wy = double(r.m[0][2]) - r.m[2][0];
  const double wz = double(r.m[1][0]) - r.m[0][1];
  const double sin_a = std::sqrt(wx * wx + wy * wy + wz * wz) / 2;
  const double cos_a = (double(r.m[0][0]) + r.m[1][1] + r.m[2][2] - 1) / 2;
  const double angle = std::atan2(sin_a, cos_a);
  if (sin_a < 1e-12 && cos_a > 0) return {float(wx / 2), float(wy / 2), float(wz / 2)};
  if (cos_a > -0.5) {
    const double k = angle / (2 * sin_a);
    return {float(wx * k), float(wy * k), float(wz * k)};
  }
  // Past 120 degrees the antisymmetric part is small: read the axis off the symmetric
  // part, (R + R^T)/2 - cos(a) I = (1 - cos(a)) k k^T, from its largest diagonal entry.
  const double one_minus_cos = 1 - cos_a;
  int i = 0;
  if (r.m[1][1] > r.m[i][i]) i = 1;
  if (r.m[2][2] > r.m[i][i]) i = 2;
  double k[3];
  k[i] = std::sqrt(std::max(0.0, (double(r.m[i][i]) - cos_a) / one_minus_cos));
  for (int j = 0; j < 3; ++j)
    if (j != i) k[j] = (double(r.m[i][j]) + r.m[j][i]) / (2 * one_minus_cos * k[i]);
  const double norm = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
  for (double& v : k) v /= norm;
  // The sign of the axis follows the antisymmetric part (undetermined only at pi).
  if (k[0] * wx + k[1] * wy + k[2] * wz < 0)
    for (double& v : k) v = -v;
  return {float(k[0] * angle), float(k[1] * angle), float(k[2] * angle)};
}

}  // namespace felt
