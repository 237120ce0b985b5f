// The cancel state: per thread, replaced by each CancelScope and restored after it.
#include "util/cancel.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>

namespace felt {

using CancelClock = std::chrono::steady_clock;

struct CancelState {
  CancelClock::time_point deadline = CancelClock::time_point::max();
  double seconds = 0;
  std::function<bool()> interrupted;
  std::atomic<bool> stopped{false};
  std::mutex mutex;  // guards reason and by_host, written once by the thread that stops
  std::string reason;
  bool by_host = false;
};

namespace {

thread_local CancelState* t_state = nullptr;

[[noreturn]] void throw_stop(CancelState& s) {
  std::lock_guard<std::mutex> lock(s.mutex);
  throw Cancelled(s.reason, s.by_host);
}

[[noreturn]] void stop(CancelState& s, std::string reason, bool by_host) {
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    if (!s.stopped.load()) {  // the first thread to stop says why
      s.reason = std::move(reason);
      s.by_host = by_host;
      s.stopped.store(true);
    }
  }
  throw_stop(s);
}

std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", s);
  return text;
}

}  // namespace

CancelScope::CancelScope(double seconds, std::function<bool()> interrupted) : previous_(t_state) {
  auto* s = new CancelState;
  if (seconds > 0) {
    s->seconds = seconds;
    s->deadline =
        CancelClock::now() + std::chrono::duration_cast<CancelClock::duration>(std::chrono::duration<double>(seconds));
  }
  if (previous_ && previous_->deadline < s->deadline) {
    s->deadline = previous_->deadline;
    s->seconds = previous_->seconds;
  }
  s->interrupted = interrupted ? std::move(interrupted) : previous_ ? previous_->interrupted : nullptr;
  t_state = s;
}

CancelScope::~CancelScope() {
  delete t_state;
  t_state = previous_;
}

CancelState* current_cancel_state() { return t_state; }

CancelBinding::CancelBinding(CancelState* state) : previous_(t_state) { t_state = state; }
CancelBinding::~CancelBinding() { t_state = previous_; }

void poll_cancel() {
  CancelState* s = t_state;
  if (!s) return;
  if (s->stopped.load(std::memory_order_acquire)) throw_stop(*s);
  if (s->deadline == CancelClock::time_point::max() && !s->interrupted) return;
  const CancelClock::time_point now = CancelClock::now();
  if (now > s->deadline) stop(*s, "stopped after " + seconds_text(s->seconds) + " s (the time limit)", false);
  if (s->interrupted && s->interrupted()) stop(*s, "interrupted", true);
}

}  // namespace felt
