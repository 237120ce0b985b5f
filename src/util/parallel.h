// Every parallel loop in FELT: thread-count control and for_each_batch (oneTBB underneath).
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdint>
#include <utility>

#ifdef FELT_TSAN
#include <atomic>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>
#endif

#include "util/cancel.h"
#include "util/progress.h"
#include "util/thread_count.h"

namespace felt {

#ifndef FELT_TSAN

// State each thread keeps across the batches it runs (an evaluator, scratch buffers),
// built on first use by the thread; iterate it afterwards to gather statistics.
template <class T>
using PerThread = tbb::enumerable_thread_specific<T>;

// Runs body(state, begin, end) for the batches [0, size), [size, 2 size), ... of
// [0, count), on all cores, advancing `progress` (if any) once per batch. Batches are
// fixed slices of the index range whatever the thread count, and a body writes only
// what its own indices own, so results are bit-identical for any number of threads.
// Each batch first polls the caller's cancel state (util/cancel.h): a spent time budget
// or an interrupt ends the loop with felt::Cancelled.
template <class T, class Body>
void for_each_batch(int64_t count, int64_t size, PerThread<T>& state, Body&& body, Progress* progress = nullptr) {
  if (count <= 0) return;
  const int64_t batches = (count + size - 1) / size;
  CancelState* const cancel = current_cancel_state();
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, batches), [&](const tbb::blocked_range<int64_t>& r) {
    const CancelBinding bound(cancel);
    T& local = state.local();
    for (int64_t b = r.begin(); b != r.end(); ++b) {
      poll_cancel();
      body(local, b * size, std::min(count, (b + 1) * size));
      if (progress) progress->advance();
    }
  });
}

// Runs f, whose parallel loops may be nested in an outer one, so that a thread waiting
// for them runs only their batches, never another of the outer loop's: work done once
// under a lock (std::call_once) that an outer batch could ask for again would otherwise
// deadlock on its own thread.
template <class F>
void isolated(F&& f) {
  tbb::this_task_arena::isolate(std::forward<F>(f));
}

#else  // The ThreadSanitizer build (preset tsan).

// Debian's libtbb is not built with ThreadSanitizer, so the synchronisation inside it
// (spawning, stealing, joining tasks) is invisible and every parallel loop reports
// races that are not there. The tsan build therefore runs the same batches on plain
// std::threads, which TSan understands: what it checks is FELT's code, the bodies and
// the state they share, under the same contract (fixed batches, per-thread state).
template <class T>
class PerThread {
 public:
  template <class Make>
  explicit PerThread(Make make) : make_(std::move(make)) {}
  PerThread() : make_([] { return T(); }) {}
  T& local() {
    std::lock_guard<std::mutex> lock(mutex_);
    auto [it, inserted] = index_.try_emplace(std::this_thread::get_id(), items_.size());
    if (inserted) items_.push_back(make_());
    return items_[it->second];
  }
  auto begin() { return items_.begin(); }
  auto end() { return items_.end(); }
  auto begin() const { return items_.begin(); }
  auto end() const { return items_.end(); }

 private:
  std::function<T()> make_;
  std::mutex mutex_;
  std::map<std::thread::id, size_t> index_;
  std::deque<T> items_;  // stable addresses as threads arrive
};

template <class T, class Body>
void for_each_batch(int64_t count, int64_t size, PerThread<T>& state, Body&& body, Progress* progress = nullptr) {
  if (count <= 0) return;
  const int64_t batches = (count + size - 1) / size;
  std::atomic<int64_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  CancelState* const cancel = current_cancel_state();
  auto work = [&] {
    try {
      const CancelBinding bound(cancel);
      T& local = state.local();
      for (int64_t b; (b = next.fetch_add(1)) < batches;) {
        poll_cancel();
        body(local, b * size, std::min(count, (b + 1) * size));
        if (progress) progress->advance();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next.store(batches);
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < thread_count(); ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
}

// Plain threads steal nothing: nothing to isolate.
template <class F>
void isolated(F&& f) {
  f();
}

#endif

}  // namespace felt
