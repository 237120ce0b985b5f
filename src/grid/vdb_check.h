// A structural check of a .vdb file before OpenVDB reads it.
#pragma once

#include <string>

namespace felt {

// The bytes of the .vdb file `path`, checked and ready for OpenVDB's stream reader, or
// felt::Error saying why it cannot be read. Checked: the magic number and version,
// every length-prefixed string and metadata value, the grid count, and each grid's
// offsets against the file (a truncated file has grids that end past its end), and
// that each grid's transform names a map. OpenVDB trusts these lengths and allocates
// whatever they say; checked first, a corrupt file is refused in microseconds.
//
// The copy leaves out each grid's "__delayedload" metadata: an index for delayed
// loading (which FELT does not use) whose blosc-compressed arrays OpenVDB 10 decodes
// without bounds, so a damaged one crashes the reader.
std::string checked_vdb_bytes(const std::string& path);

}  // namespace felt
