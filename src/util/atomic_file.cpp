// Temporary-file-and-rename output.
#include "util/atomic_file.h"

#include <fcntl.h>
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

// Creates a new, empty temporary beside `target` that no link can redirect: O_EXCL
// fails on any existing name (a stale temporary, a planted symlink), and another name is
// tried. Threads and processes writing the same target get different temporaries.
std::string create_temporary(const std::string& target, const std::string& path) {
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string temp = target + ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return temp;
    }
    if (errno != EEXIST) throw Error("cannot write '" + path + "': " + std::strerror(errno));
  }
  throw Error("cannot write '" + path + "': no free temporary name beside it");
}

}  // namespace

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  // Where the bytes land (through a linked output to its target, so the link stays a
  // link), checked against the sandbox; the temporary is its sibling, so the rename
  // stays in one folder.
  const std::string target = check_output_path(path).string();
  const std::string temp = create_temporary(target, path);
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
