// The felt executable: the command line of tools/felt/cli.cpp.
#include <cstdio>
#include <exception>
#include <new>

#include "cli.h"

// The last resort: nothing thrown may end the program in std::terminate.
int main(int argc, char** argv) {
  try {
    return felt::cli_main(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "felt: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "felt: internal error: %s\n", e.what());
    return 3;
  } catch (...) {
    std::fprintf(stderr, "felt: internal error: an unknown exception\n");
    return 3;
  }
}
