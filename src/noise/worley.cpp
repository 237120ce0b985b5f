// Exact nearest-feature-point search for cellular noise.
#include "noise/worley.h"

#include <cmath>

#include "math/hash_rng.h"

namespace felt {

void worley_noise(uint32_t seed, float x, float y, float z, int order, float* out) {
  const int n = order == 0 ? 1 : (order == 1 ? 4 : 10);
  for (int i = 0; i < n; ++i) out[i] = 0;
  if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) || std::fabs(x) > 1e7f || std::fabs(y) > 1e7f ||
      std::fabs(z) > 1e7f)
    return;
  const int cx = int(std::floor(x)), cy = int(std::floor(y)), cz = int(std::floor(z));
  const float fx = x - float(cx), fy = y - float(cy), fz = z - float(cz);
  // Squared distance from the point to the nearest face of the cell at offset (d) on one
  // axis; lets the search skip cells that cannot beat the best so far.
  auto gap2 = [](float f, int d) {
    const float g = d < 0 ? f + float(-d - 1) : (d > 0 ? float(d) - f : 0.0f);
    return g * g;
  };
  float best = 1e30f, px = 0, py = 0, pz = 0;
  for (int dz = -2; dz <= 2; ++dz) {
    const float gz = gap2(fz, dz);
    if (gz >= best) continue;
    for (int dy = -2; dy <= 2; ++dy) {
      const float gy = gz + gap2(fy, dy);
      if (gy >= best) continue;
      for (int dx = -2; dx <= 2; ++dx) {
        if (gy + gap2(fx, dx) >= best) continue;
        const uint32_t ux = uint32_t(cx + dx), uy = uint32_t(cy + dy), uz = uint32_t(cz + dz);
        const uint32_t h = hash32(seed, ux, uy, uz);
        const float qx = float(dx) + unit_float(mix32(h ^ 0x1u));
        const float qy = float(dy) + unit_float(mix32(h ^ 0x2u));
        const float qz = float(dz) + unit_float(mix32(h ^ 0x3u));
        const float ex = fx - qx, ey = fy - qy, ez = fz - qz;
        const float d2 = ex * ex + ey * ey + ez * ez;
        if (d2 < best) {
          best = d2;
          px = ex;
          py = ey;
          pz = ez;
        }
      }
    }
  }
  const float d = std::sqrt(best);
  out[0] = d;
  if (order == 0 || d == 0) return;
  const float nx = px / d, ny = py / d, nz = pz / d;
  out[1] = nx;
  out[2] = ny;
  out[3] = nz;
  if (order == 1) return;
  // Hessian of |x - p| is (I - n n^T) / d.
  out[4] = (1 - nx * nx) / d;
  out[5] = -nx * ny / d;
  out[6] = -nx * nz / d;
  out[7] = (1 - ny * ny) / d;
  out[8] = -ny * nz / d;
  out[9] = (1 - nz * nz) / d;
}

}  // namespace felt
