// Reporting of internal invariant failures.
#include "util/error.h"

#include <cstdio>
#include <cstdlib>

namespace felt {

void internal_error(const char* file, int line, const char* condition) {
  std::fprintf(stderr,
               "felt: internal error: %s:%d: assertion failed: %s\n"
               "This is a bug in FELT, not in your script; please report it.\n",
               file, line, condition);
  std::abort();
}

}  // namespace felt
