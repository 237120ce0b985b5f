// Mesh measures.
#include "geom/mesh.h"

#include <cmath>
#include <map>

namespace felt {

double Mesh::area() const {
  double a = 0;
  for (const auto& t : triangles) {
    const Vec3 e1 = vertices[t[1]] - vertices[t[0]], e2 = vertices[t[2]] - vertices[t[0]];
    a += 0.5 * double(length(cross(e1, e2)));
  }
  return a;
}

double Mesh::volume() const {
  double v = 0;
  for (const auto& t : triangles) {
    const Vec3 &a = vertices[t[0]], &b = vertices[t[1]], &c = vertices[t[2]];
    v += double(dot(a, cross(b, c))) / 6.0;
  }
  return v;
}

bool Mesh::is_closed() const {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;  // directed edge -> count
  for (const auto& t : triangles)
    for (int i = 0; i < 3; ++i) ++edges[{t[size_t(i)], t[size_t((i + 1) % 3)]}];
  for (const auto& [e, n] : edges) {
    if (n != 1) return false;
    auto back = edges.find({e.second, e.first});
    if (back == edges.end() || back->second != 1) return false;
  }
  return !triangles.empty();
}

}  // namespace felt
