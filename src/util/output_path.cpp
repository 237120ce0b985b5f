// Output path checks and the write sandbox.
#include "util/output_path.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>

#include "util/error.h"

namespace felt {

namespace fs = std::filesystem;

namespace {

std::mutex g_root_mutex;
std::string g_root;

// `inner` is `root` or below it (both absolute and canonical).
bool within(const fs::path& inner, const fs::path& root) {
  auto i = inner.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++i)
    if (i == inner.end() || *i != *r) return false;
  return true;
}

}  // namespace

void confine_writes_to(const std::string& dir) {
  std::string root;
  if (!dir.empty()) {
    std::error_code ec;
    const fs::path canonical = fs::canonical(dir, ec);
    if (ec || !fs::is_directory(canonical)) throw Error("the sandbox '" + dir + "' is not an existing directory");
    root = canonical.string();
  }
  std::lock_guard<std::mutex> lock(g_root_mutex);
  g_root = root;
}

const std::string& write_root() {
  std::lock_guard<std::mutex> lock(g_root_mutex);
  return g_root;
}

void check_output_path(const std::string& path) {
  if (path.empty()) throw Error("cannot write a file with an empty name");
  std::error_code ec;
  // Symlinks and ".." are resolved as far as the path exists: what is checked is where
  // the bytes would really land.
  const fs::path real = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (ec) throw Error("cannot write '" + path + "': " + ec.message());
  const fs::path folder = real.parent_path();
  struct stat st;
  if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw Error("cannot write '" + path + "': the folder '" + folder.string() + "' does not exist");
  if (::access(folder.c_str(), W_OK) != 0)
    throw Error("cannot write '" + path + "': the folder '" + folder.string() + "' is not writable (" +
                std::strerror(errno) + ")");
  if (::stat(real.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw Error("cannot write '" + path + "': it is a directory");
  const std::string root = write_root();
  if (!root.empty() && !within(real, fs::path(root)))
    throw Error("cannot write '" + path + "': it is outside the sandbox '" + root + "'");
}

}  // namespace felt
