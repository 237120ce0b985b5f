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
  // operations, spelled out over locals so that the loop runs at vector width (the same
  // bits: Domain.RowsOfCellCentresAreCellCentersBits). Indices convert from 32 bits
  // where they fit (the same float; AVX2 converts no 64-bit integers).
  void cell_centres(int64_t i0, int64_t count, int64_t j, int64_t k, float* __restrict x, float* __restrict y,
                    float* __restrict z) const {
    const Vec3 o = origin_, h = cell_size_, r0 = rotation_.row(0), r1 = rotation_.row(1), r2 = rotation_.row(2);
    const float ly = (float(j) + 0.5f) * h.y, lz = (float(k) + 0.5f) * h.z;
    const auto put = [&](int64_t q, float fi) {
      const float lx = (fi + 0.5f) * h.x;
      x[q] = o.x + (r0.x * lx + r0.y * ly + r0.z * lz);
      y[q] = o.y + (r1.x * lx + r1.y * ly + r1.z * lz);
      z[q] = o.z + (r2.x * lx + r2.y * ly + r2.z * lz);
    };
    if (i0 >= 0 && i0 + count <= INT32_MAX) {
      const int32_t first = int32_t(i0), n = int32_t(count);
      for (int32_t q = 0; q < n; ++q) put(q, float(first + q));
    } else {
      for (int64_t q = 0; q < count; ++q) put(q, float(i0 + q));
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
