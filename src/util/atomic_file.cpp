// Temporary-file-and-rename output.
#include "util/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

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

// Temporaries being written, for the signal handler to remove: a fixed table a handler
// can read without locks or allocation (unlink is async-signal-safe).
constexpr int kSlots = 64;
struct TempSlot {
  std::atomic<bool> used{false};
  char path[PATH_MAX];
};
TempSlot g_slots[kSlots];

extern "C" void remove_temporaries_and_reraise(int sig) {
  for (TempSlot& s : g_slots)
    if (s.used.load()) ::unlink(s.path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// SIGINT, SIGTERM and SIGHUP remove the temporaries, then end the process as the signal
// would have (handlers the program installed itself are left alone).
void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_DFL)
        std::signal(sig, remove_temporaries_and_reraise);
    }
  });
}

// Registers `temp` for removal on a signal while it exists.
class TempGuard {
 public:
  explicit TempGuard(const std::string& temp) {
    install_handlers();
    if (temp.size() >= PATH_MAX) return;
    for (TempSlot& s : g_slots) {
      bool expected = false;
      if (s.used.load() || !s.used.compare_exchange_strong(expected, true)) continue;
      // A handler that runs between the claim and the copy unlinks a stale name (one
      // already renamed away, so nothing): harmless.
      std::memcpy(s.path, temp.c_str(), temp.size() + 1);
      slot_ = &s;
      return;
    }
  }
  ~TempGuard() {
    if (slot_) slot_->used.store(false);
  }
  TempGuard(const TempGuard&) = delete;
  TempGuard& operator=(const TempGuard&) = delete;

 private:
  TempSlot* slot_ = nullptr;
};

}  // namespace

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  check_output_path(path);
  const std::string target = resolved_target(path);
  const std::string temp = target + ".tmp" + std::to_string(::getpid());
  const TempGuard guard(temp);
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
