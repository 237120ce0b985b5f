// Spatial control of parameters (ch. 3.6): fields from point attributes.
#pragma once

#include <string>

#include "geom/mesh.h"
#include "grid/grid_data.h"

namespace felt {

// Splats a sphere of `radius` around every vertex of `mesh` carrying its value of
// `attribute` into a cache over `domain`: each cell holds the weighted average of the
// spheres covering it (weights fall smoothly from 1 at a vertex to 0 at `radius`), and
// `fallback` where none does. Throws felt::Error for a missing attribute.
GridRef splat_attribute(const Mesh& mesh, const std::string& attribute, const Domain& domain, float radius,
                        float fallback = 0);

}  // namespace felt
