// Output path checks.
#include "util/output_path.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <system_error>

#include "util/error.h"
#include "util/sandbox.h"

namespace felt {

namespace fs = std::filesystem;

fs::path output_target(const std::string& path) {
  if (path.empty()) throw Error("cannot write a file with an empty name");
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (ec) throw Error("cannot write '" + path + "': " + ec.message());
  // The last component is what open() would follow; the folders above it are resolved
  // by fs::canonical below.
  for (int links = 0;; ++links) {
    struct stat st;
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) break;
    if (links == 40) throw Error("cannot write '" + path + "': too many levels of symbolic links");
    char to[PATH_MAX];
    const ssize_t n = ::readlink(p.c_str(), to, sizeof to - 1);
    if (n <= 0) throw Error("cannot write '" + path + "': " + std::strerror(errno));
    const fs::path next(std::string(to, size_t(n)));
    p = next.is_absolute() ? next : p.parent_path() / next;
  }
  const fs::path name = p.filename();
  if (name.empty() || name == "." || name == "..") throw Error("cannot write '" + path + "': it is a directory");
  const fs::path folder = fs::canonical(p.parent_path(), ec);
  if (ec || !fs::is_directory(folder))
    throw Error("cannot write '" + path + "': the folder '" + p.parent_path().lexically_normal().string() +
                "' does not exist");
  return folder / name;
}

fs::path check_output_path(const std::string& path) {
  const fs::path target = output_target(path);
  if (const std::string why = sandbox_refuses_write(target); !why.empty())
    throw Error("cannot write '" + path + "': " + why);
  const fs::path folder = target.parent_path();
  if (::access(folder.c_str(), W_OK) != 0)
    throw Error("cannot write '" + path + "': the folder '" + folder.string() + "' is not writable (" +
                std::strerror(errno) + ")");
  struct stat st;
  if (::stat(target.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw Error("cannot write '" + path + "': it is a directory");
  return target;
}

}  // namespace felt
