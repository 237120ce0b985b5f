// Oriented domains and their world <-> index transforms.
#include "math/domain.h"

#include <cmath>
#include <cstdio>

#include "math/rotation.h"
#include "util/error.h"

namespace felt {

namespace {

void check_positive(const char* what, const Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(v[i]) && v[i] > 0)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "domain %s must be positive and finite, got (%g, %g, %g)", what, double(v.x),
                    double(v.y), double(v.z));
      throw Error(buf);
    }
  }
}

void check_finite(const char* what, const Vec3& v) {
  if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)))
    throw Error(std::string("domain ") + what + " must be finite");
}

}  // namespace

Domain::Domain(const Vec3& origin, const Vec3& lengths, const Vec3& orientation, const Vec3& cell_size)
    : origin_(origin), lengths_(lengths), orientation_(orientation), rotation_(rotation_matrix(orientation)) {
  check_finite("origin", origin);
  check_finite("orientation", orientation);
  check_positive("lengths", lengths);
  check_positive("cell sizes", cell_size);
  for (int i = 0; i < 3; ++i) {
    const double n = std::round(double(lengths[i]) / double(cell_size[i]));
    if (n > 1e9) throw Error("domain has more than 1e9 cells along one axis");
    cells_[i] = n < 1 ? 1 : int64_t(n);
    cell_size_[i] = float(double(lengths[i]) / double(cells_[i]));
  }
}

Domain Domain::with_cells(const Vec3& origin, const Vec3& lengths, const Vec3& orientation,
                          const std::array<int64_t, 3>& cells) {
  for (int64_t n : cells)
    if (n < 1) throw Error("a domain needs at least one cell per axis");
  Vec3 cell;
  for (int i = 0; i < 3; ++i) cell[i] = float(double(lengths[i]) / double(cells[i]));
  Domain d(origin, lengths, orientation, cell);
  d.cells_ = cells;
  d.cell_size_ = cell;
  return d;
}

Vec3 Domain::to_local(const Vec3& world) const { return (world - origin_) * rotation_; }

Vec3 Domain::to_index(const Vec3& world) const {
  const Vec3 l = to_local(world);
  return {l.x / cell_size_.x - 0.5f, l.y / cell_size_.y - 0.5f, l.z / cell_size_.z - 0.5f};
}

bool Domain::contains(const Vec3& world) const {
  const Vec3 l = to_local(world);
  return l.x >= 0 && l.y >= 0 && l.z >= 0 && l.x <= lengths_.x && l.y <= lengths_.y && l.z <= lengths_.z;
}

Domain::Affine Domain::world_to_index() const {
  // index_i = (R^T (x - o))_i / h_i - 1/2
  Affine t;
  const Mat3 rt = rotation_.transposed();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t.a.m[i][j] = rt.m[i][j] / cell_size_[i];
  const Vec3 ao = t.a * origin_;
  t.b = Vec3(-ao.x - 0.5f, -ao.y - 0.5f, -ao.z - 0.5f);
  return t;
}

std::string Domain::describe() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%lldx%lldx%lld cells of (%g, %g, %g)", static_cast<long long>(cells_[0]),
                static_cast<long long>(cells_[1]), static_cast<long long>(cells_[2]), double(cell_size_.x),
                double(cell_size_.y), double(cell_size_.z));
  return buf;
}

}  // namespace felt
