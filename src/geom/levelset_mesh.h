// Meshes to level sets and back, through OpenVDB (ch. 3.2, 5.2).
#pragma once

#include "field/field.h"
#include "geom/mesh.h"
#include "grid/grid_data.h"

namespace felt {

// The signed distance to a closed mesh, positive inside (the notes' convention), over
// `domain`, exact within `bandwidth` cells of the surface and clamped to +-bandwidth
// cells beyond. Outside the domain it reads as "outside". (OpenVDB computes it on cubic
// voxels of the domain's finest cell size; other cells are sampled from those.)
GridRef mesh_to_levelset(const Mesh& mesh, const Domain& domain, float bandwidth = 3);

// The zero surface of a level set (positive inside) sampled over `domain`, as
// triangles facing outward. Surface that leaves the domain is cut open there.
Mesh levelset_to_mesh(const Field& levelset, const Domain& domain);

}  // namespace felt
