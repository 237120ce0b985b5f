// The felt executable: the command line of tools/felt/cli.cpp.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>

#include "cli.h"

namespace {

// What felt printed must have arrived: a full disk or a closed pipe under `print`
// output is a failed run, not a silent success.
int checked_output(int status) {
  std::cout.flush();
  const bool lost = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout);
  if (!lost) return status;
  std::fprintf(stderr, "felt: error: cannot write the standard output: %s\n",
               errno ? std::strerror(errno) : "write failed");
  return status ? status : 1;
}

}  // namespace

// The last resort: nothing thrown may end the program in std::terminate.
int main(int argc, char** argv) {
  try {
    return checked_output(felt::cli_main(argc, argv));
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
