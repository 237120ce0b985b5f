// run_isolated: fork, a pipe for the result, and waitpid.
#include "util/isolated.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include "util/error.h"

namespace felt {

namespace {

bool write_all(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w, n -= size_t(w);
  }
  return true;
}

}  // namespace

std::string run_isolated(const std::string& what, const std::function<std::string()>& work) {
  int fds[2];
  if (::pipe(fds) != 0) throw Error(what + ": cannot create a pipe: " + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]), ::close(fds[1]);
    throw Error(what + ": cannot start a process: " + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    // A library's own complaint on its way down ("Assertion ... failed") is not the
    // user's message: the parent reports what happened.
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 2), ::close(null);
    // One status byte (0 result, 1 error message), then the bytes.
    std::string out;
    char status = 0;
    try {
      out = work();
    } catch (const Error& e) { status = 1, out = e.what(); } catch (const std::exception& e) {
      status = 1, out = what + ": " + e.what();
    }
    const bool ok = write_all(fds[1], &status, 1) && write_all(fds[1], out.data(), out.size());
    ::close(fds[1]);
    ::_exit(ok ? 0 : 3);  // no destructors, no atexit handlers of the parent's state
  }
  ::close(fds[1]);
  std::string bytes;
  char buf[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fds[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    bytes.append(buf, size_t(r));
  }
  ::close(fds[0]);
  int wstatus = 0;
  while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {}
  if (WIFSIGNALED(wstatus))
    throw Error(what + ": it is corrupt (reading it crashed the reader: " + strsignal(WTERMSIG(wstatus)) + ")");
  if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0 || bytes.empty())
    throw Error(what + ": it is corrupt (the reader stopped with status " + std::to_string(WEXITSTATUS(wstatus)) + ")");
  if (bytes[0] == 1) throw Error(bytes.substr(1));
  return bytes.substr(1);
}

}  // namespace felt
