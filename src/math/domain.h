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
  Vec3 to_world(const Vec3& local) const;
  // Continuous index coordinates: cell (i,j,k)'s centre is at (i,j,k).
  Vec3 to_index(const Vec3& world) const;
  Vec3 index_to_world(const Vec3& index) const;
  Vec3 cell_center(int64_t i, int64_t j, int64_t k) const { return index_to_world(Vec3(float(i), float(j), float(k))); }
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
