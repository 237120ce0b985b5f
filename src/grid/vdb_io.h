// Caches to and from OpenVDB files, the interchange format of Houdini, Blender and
// every VFX renderer. The only place FELT includes OpenVDB.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "grid/grid_data.h"

namespace felt {

// Writes grids (scalar -> FloatGrid, vector -> Vec3SGrid) under their names, atomically.
// Each grid's transform maps voxel (i,j,k) to the world centre of cell (i,j,k),
// rotation included, so other tools place it correctly; FELT's domain is also stored as
// grid metadata so reading it back reproduces the domain and the values bit for bit.
void write_vdb(const std::string& path, const std::vector<std::pair<std::string, GridRef>>& grids);

// Reads one grid (the first if `name` is empty). Grids written by other tools become a
// dense grid over their active voxels' bounding box. Throws felt::Error for a missing or
// corrupt file, a missing grid (naming those present), an unsupported value type or a
// non-affine transform.
GridRef read_vdb(const std::string& path, const std::string& name = "");

std::vector<std::string> vdb_grid_names(const std::string& path);

// What other tools see of each grid: OpenVDB's names for its value type ("float",
// "vec3s"), class ("fog volume", "unknown", ...) and vector type ("contravariant
// relative", "invariant", ...).
struct VdbGridInfo {
  std::string name, value_type, grid_class, vector_type;
};
std::vector<VdbGridInfo> vdb_grid_info(const std::string& path);

}  // namespace felt
