// FELT's version: the one this program was compiled against, and the one the library
// that was loaded says it is.
#pragma once

#define FELT_VERSION "0.1.0"

namespace felt {
const char* library_version();
}  // namespace felt
