// SIGINT during long calls: a flag FELT's loops poll, raised as KeyboardInterrupt after.
#include "unlocked.h"

#include <atomic>
#include <csignal>

namespace felt::python {

namespace {

std::atomic<bool> g_sigint{false};
int g_depth = 0;  // nested Unlocked on the main thread (changed only with the GIL held)
struct sigaction g_python_handler;

extern "C" void note_sigint(int) { g_sigint.store(true); }

bool on_main_thread() {
  const py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

}  // namespace

Unlocked::Unlocked(double seconds) : handles_sigint_(on_main_thread()) {
  if (handles_sigint_ && g_depth++ == 0) {
    g_sigint.store(false);
    struct sigaction ours {};
    ours.sa_handler = note_sigint;
    sigemptyset(&ours.sa_mask);
    ::sigaction(SIGINT, &ours, &g_python_handler);
  }
  scope_.emplace(seconds, [] { return g_sigint.load(std::memory_order_relaxed); });
  release_.emplace();
}

Unlocked::~Unlocked() {
  release_.reset();  // the GIL back first: g_depth changes under it
  scope_.reset();
  if (handles_sigint_ && --g_depth == 0) ::sigaction(SIGINT, &g_python_handler, nullptr);
}

bool Unlocked::interrupted() const { return g_sigint.load(); }

void raise_keyboard_interrupt() {
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

}  // namespace felt::python
