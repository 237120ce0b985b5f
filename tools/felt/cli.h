// The felt command line, for the executable and for `python3 -m felt`.
#pragma once

namespace felt {

// Parses argv as `felt` does and runs it; returns the exit status (0 success, 1 a
// script error, 2 a usage error). Exceptions of the library propagate.
int cli_main(int argc, char** argv);

}  // namespace felt
