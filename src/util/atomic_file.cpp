// Temporary-file-and-rename output.
#include "util/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "util/error.h"

namespace felt {

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string temp = path + ".tmp" + std::to_string(::getpid());
  try {
    write(temp);
  } catch (...) {
    std::remove(temp.c_str());
    throw;
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp.c_str());
    throw Error("cannot write '" + path + "': " + why);
  }
}

}  // namespace felt
