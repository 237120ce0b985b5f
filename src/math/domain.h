// An oriented box in world space with an optional grid of cells (ch. 1.2).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "math/mat3.h"

namespace felt {

// A domain is described as in the notes: an origin (a corner), a length along each of
// its own axes, and an orientation given as a rotation vector (axis * angle) from the
// world axes. Its grid has round(length / cell size) cells per axis, at least one; the
// cell size is then adjusted so the cells fill the box exactly. Samples live at cell
// centres.
class Domain {
 public:
  Domain() = default;
  // Throws felt::Error for non-positive or non-finite lengths or cell sizes.
  Domain(const Vec3& origin, const Vec3& lengths, const Vec3& orientation, const Vec3& cell_size);
  // A domain with a given number of cells per axis.
  static Domain with_cells(const Vec3& origin, const Vec3& lengths, const Vec3& orientation,
                           const std::array<int64_t, 3>& cells);

  const Vec3& origin() const { return origin_; }
  const Vec3& lengths() const { return lengths_; }
  const Vec3& orientation() const { return orientation_; }
  // Columns are the domain's axes in world space.
  const Mat3& rotation() const { return rotation_; }
  const Vec3& cell_size() const { return cell_size_; }
  const std::array<int64_t, 3>& cells() const { return cells_; }
  int64_t cell_count() const { return cells_[0] * cells_[1] * cells_[2]; }

  // World position -> coordinates along the domain's axes, relative to its origin.
  Vec3 to_local(const Vec3& world) const;
  // Inline, as index_to_world and cell_center: consumers visiting millions of cell
  // centres (cachewrite) then compute them in registers, the same bits.
  Vec3 to_world(const Vec3& local) const { return origin_ + rotation_ * local; }
  // Continuous index coordinates: cell (i,j,k)'s centre is at (i,j,k).
  Vec3 to_index(const Vec3& world) const;
  Vec3 index_to_world(const Vec3& index) const {
    return to_world(
        {(index.x + 0.5f) * cell_size_.x, (index.y + 0.5f) * cell_size_.y, (index.z + 0.5f) * cell_size_.z});
  }
  Vec3 cell_center(int64_t i, int64_t j, int64_t k) const { return index_to_world(Vec3(float(i), float(j), float(k))); }
  // The centres of cells (i0, j, k) .. (i0 + count - 1, j, k) into x, y, z: cell_center's
  // bits, computed from copies of the members so that the loop runs at vector width.
  void cell_centres(int64_t i0, int64_t count, int64_t j, int64_t k, float* x, float* y, float* z) const {
    const Domain d = *this;
    for (int64_t q = 0; q < count; ++q) {
      const Vec3 p = d.cell_center(i0 + q, j, k);
      x[q] = p.x, y[q] = p.y, z[q] = p.z;
    }
  }
  // Inside the closed box (boundary included).
  bool contains(const Vec3& world) const;

  // Affine world -> index map as rows of a 3x4 matrix: index = A * world + b.
  // Sampling kernels use it to avoid recomputing the composition.
  struct Affine {
    Mat3 a;
    Vec3 b;
  };
  Affine world_to_index() const;

  std::string describe() const;

 private:
  Vec3 origin_;
  Vec3 lengths_{1, 1, 1};
  Vec3 orientation_;
  Mat3 rotation_ = Mat3::identity();
  Vec3 cell_size_{1, 1, 1};
  std::array<int64_t, 3> cells_{1, 1, 1};
};

}  // namespace felt
