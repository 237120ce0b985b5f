// Stopping long work from outside it: a run's time budget (felt run --time-limit, the
// sandbox's default) and a host's interrupt (Ctrl-C in Python). Every batch of a
// parallel loop (util/parallel.h) and every few script statements poll it; a stop
// throws felt::Cancelled on the polling thread, which ends the loop as any error does.
#pragma once

#include <functional>
#include <string>

#include "util/error.h"

namespace felt {

class Cancelled : public Error {
 public:
  Cancelled(const std::string& message, bool interrupted) : Error(message), interrupted_(interrupted) {}
  bool interrupted() const { return interrupted_; }  // by the host, not by the time budget

 private:
  bool interrupted_;
};

struct CancelState;

// In force on the thread that makes it (and in the parallel loops and large-stack runs it
// starts) while it lives; a nested scope's budget never outlasts its parent's. Threads
// of a host (Python threads) each have their own.
class CancelScope {
 public:
  // `seconds` <= 0: no time budget. `interrupted`, if given, is called at every poll,
  // on any thread, and stops the work when true: it must be cheap and thread-safe (the
  // Python module's reads a flag its SIGINT handler sets).
  explicit CancelScope(double seconds, std::function<bool()> interrupted = {});
  ~CancelScope();
  CancelScope(const CancelScope&) = delete;
  CancelScope& operator=(const CancelScope&) = delete;

 private:
  CancelState* previous_;
};

// For parallel loops: the caller's state, bound on each worker for the batches it runs
// for that caller (and the loops nested in them).
CancelState* current_cancel_state();
class CancelBinding {
 public:
  explicit CancelBinding(CancelState* state);
  ~CancelBinding();
  CancelBinding(const CancelBinding&) = delete;
  CancelBinding& operator=(const CancelBinding&) = delete;

 private:
  CancelState* previous_;
};

// Throws Cancelled once the time budget is spent or the host has interrupted; costs a
// thread-local load when no scope is in force.
void poll_cancel();

}  // namespace felt
