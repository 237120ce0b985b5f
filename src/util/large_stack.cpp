// pthread-based large-stack runner.
#include "util/large_stack.h"

#include <pthread.h>

#include <exception>

#include "util/cancel.h"
#include "util/error.h"

namespace felt {

namespace {

struct Job {
  const std::function<void()>* fn;
  CancelState* cancel;  // the caller's time budget and interrupts hold on the new thread
  std::exception_ptr error;
};

void* trampoline(void* arg) {
  Job* job = static_cast<Job*>(arg);
  const CancelBinding bound(job->cancel);
  try {
    (*job->fn)();
  } catch (...) { job->error = std::current_exception(); }
  return nullptr;
}

}  // namespace

void run_with_stack(size_t bytes, const std::function<void()>& fn) {
  Job job{&fn, current_cancel_state(), nullptr};
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, bytes);
  pthread_t thread;
  const int rc = pthread_create(&thread, &attr, trampoline, &job);
  pthread_attr_destroy(&attr);
  if (rc != 0) {
    fn();  // could not get a thread: fall back to the current stack
    return;
  }
  pthread_join(thread, nullptr);
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace felt
