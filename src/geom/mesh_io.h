// OBJ and PLY reading and writing. Errors name the file and the line (OBJ, PLY
// header) or element (PLY body) of the bad record.
#pragma once

#include <string>

#include "geom/mesh.h"

namespace felt {

// By extension (.obj or .ply). Polygons are fanned into triangles. PLY reads ascii and
// binary little-endian files; extra per-vertex float properties become attributes.
Mesh read_mesh(const std::string& path);
// .obj (attributes are not stored) or .ply (binary little-endian, with attributes);
// written atomically.
void write_mesh(const std::string& path, const Mesh& mesh);

}  // namespace felt
