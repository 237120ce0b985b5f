// Temporary-file-and-rename output.
#include "util/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "util/error.h"
#include "util/output_path.h"

namespace felt {

namespace {

// Where the bytes of `path` really go: through symlinks to the file they name, so that
// replacing a linked output keeps the link and updates its target.
std::string resolved_target(const std::string& path) {
  struct stat st;
  if (::lstat(path.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return path;
  char buf[PATH_MAX];
  if (::realpath(path.c_str(), buf)) return buf;
  // A dangling link: write where it points (relative to the link's folder).
  const ssize_t n = ::readlink(path.c_str(), buf, sizeof buf - 1);
  if (n <= 0) return path;
  const std::string to(buf, size_t(n));
  const size_t slash = path.find_last_of('/');
  return to[0] == '/' || slash == std::string::npos ? to : path.substr(0, slash + 1) + to;
}

}  // namespace

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  check_output_path(path);
  const std::string target = resolved_target(path);
  const std::string temp = target + ".tmp" + std::to_string(::getpid());
  try {
    write(temp);
  } catch (...) {
    std::remove(temp.c_str());
    throw;
  }
  // A replaced file keeps its permissions (a 600 image stays private).
  struct stat old;
  if (::stat(target.c_str(), &old) == 0) ::chmod(temp.c_str(), old.st_mode & 07777);
  if (std::rename(temp.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp.c_str());
    throw Error("cannot write '" + path + "': " + why);
  }
}

}  // namespace felt
