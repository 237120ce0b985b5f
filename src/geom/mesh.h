// Triangle meshes with per-vertex attributes: the `shape` of scripts.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "math/vec3.h"

namespace felt {

struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise seen from outside
  // Per-vertex scalar attributes by name, each the size of `vertices`.
  std::map<std::string, std::vector<float>> attributes;

  double area() const;
  // Signed volume enclosed (positive for outward-facing triangles); meaningful for
  // closed meshes.
  double volume() const;
  // Every edge shared by exactly two triangles, in opposite directions.
  bool is_closed() const;
};

}  // namespace felt
