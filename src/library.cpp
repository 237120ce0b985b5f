// libfelt.so: the layers' static libraries linked whole into one shared library
// (src/CMakeLists.txt). Its one function of its own says which version was loaded.
#include "felt/version.h"

namespace felt {

const char* library_version() { return FELT_VERSION; }

}  // namespace felt
