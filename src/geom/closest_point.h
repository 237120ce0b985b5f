// The closest point of a triangle mesh to a query point, with its barycentric weights:
// for sampling a shape's vertex attributes anywhere near it (attribute transfer, ch. 4.3).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "geom/mesh.h"

namespace felt {

struct SurfacePoint {
  uint32_t triangle = 0;
  std::array<float, 3> weights{};  // of the triangle's vertices, summing to 1
  Vec3 point;
  float distance2 = 0;
};

// A uniform grid of the mesh's triangles (by their bounding boxes, about one triangle
// per cell); a query searches shells of cells outward until no nearer triangle can be
// left. The mesh must outlive the locator and have at least one triangle.
class TriangleLocator {
 public:
  explicit TriangleLocator(const Mesh& mesh);
  SurfacePoint closest(const Vec3& p) const;

 private:
  int64_t cell_of(float x, int axis) const;
  const Mesh& mesh_;
  Vec3 lo_;
  float cell_ = 1;
  std::array<int64_t, 3> n_{};
  std::vector<uint32_t> start_;  // triangles of cell c: items_[start_[c] .. start_[c + 1])
  std::vector<uint32_t> items_;
};

// The closest point of triangle (a, b, c) to p, as weights of a, b, c.
std::array<float, 3> closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace felt
