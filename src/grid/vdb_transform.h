// The OpenVDB transform of a FELT domain (for the .cpp files that use OpenVDB only).
#pragma once

#include <openvdb/math/Mat4.h>

#include "math/domain.h"

namespace felt {

// Row-vector matrix (OpenVDB's convention) from index space to world space: voxel
// (i,j,k) lands on the world centre of cell (i,j,k), rotation included.
inline openvdb::Mat4d index_to_world_matrix(const Domain& d) {
  const Mat3& r = d.rotation();
  const Vec3 h = d.cell_size();
  openvdb::Mat4d m = openvdb::Mat4d::identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = double(r.m[j][i]) * double(h[i]);
  const Vec3 centre0 = d.index_to_world(Vec3(0, 0, 0));
  m(3, 0) = centre0.x;
  m(3, 1) = centre0.y;
  m(3, 2) = centre0.z;
  return m;
}

}  // namespace felt
