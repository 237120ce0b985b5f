// Attribute splatting: a weighted average of spheres, accumulated per cell.
#include "geom/splat.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace felt {

GridRef splat_attribute(const Mesh& mesh, const std::string& attribute, const Domain& domain, float radius,
                        float fallback) {
  auto it = mesh.attributes.find(attribute);
  if (it == mesh.attributes.end()) {
    std::string names;
    for (const auto& [n, v] : mesh.attributes) names += (names.empty() ? "" : ", ") + n;
    throw Error("the shape has no attribute '" + attribute + "'" +
                (names.empty() ? std::string(" (it has none)") : " (it has " + names + ")"));
  }
  if (!(radius > 0) || !std::isfinite(radius)) throw Error("splat radius must be positive");
  const std::vector<float>& values = it->second;
  auto grid = std::make_shared<GridData>(domain, 1, fallback);
  std::vector<double> sum(size_t(domain.cell_count()), 0.0), weight(size_t(domain.cell_count()), 0.0);
  const Vec3 h = domain.cell_size();
  const int64_t nx = domain.cells()[0], ny = domain.cells()[1], nz = domain.cells()[2];
  // Vertices in order, cells in order: the sums are the same on every run.
  for (size_t v = 0; v < mesh.vertices.size() && v < values.size(); ++v) {
    const Vec3 c = domain.to_index(mesh.vertices[v]);
    const int64_t r[3] = {int64_t(std::ceil(radius / h.x)), int64_t(std::ceil(radius / h.y)),
                          int64_t(std::ceil(radius / h.z))};
    const int64_t lo[3] = {std::max<int64_t>(0, int64_t(std::floor(c.x)) - r[0]),
                           std::max<int64_t>(0, int64_t(std::floor(c.y)) - r[1]),
                           std::max<int64_t>(0, int64_t(std::floor(c.z)) - r[2])};
    const int64_t hi[3] = {std::min<int64_t>(nx - 1, int64_t(std::ceil(c.x)) + r[0]),
                           std::min<int64_t>(ny - 1, int64_t(std::ceil(c.y)) + r[1]),
                           std::min<int64_t>(nz - 1, int64_t(std::ceil(c.z)) + r[2])};
    for (int64_t k = lo[2]; k <= hi[2]; ++k)
      for (int64_t j = lo[1]; j <= hi[1]; ++j)
        for (int64_t i = lo[0]; i <= hi[0]; ++i) {
          const float d = length(domain.cell_center(i, j, k) - mesh.vertices[v]) / radius;
          if (d >= 1) continue;
          const double w = double((1 - d * d) * (1 - d * d));  // smooth, compact
          const size_t at = size_t((k * ny + j) * nx + i);
          sum[at] += w * double(values[v]);
          weight[at] += w;
        }
  }
  float* out = grid->mutable_data();
  for (size_t i = 0; i < sum.size(); ++i) out[i] = weight[i] > 0 ? float(sum[i] / weight[i]) : fallback;
  return grid;
}

}  // namespace felt
