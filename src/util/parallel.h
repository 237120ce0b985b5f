// Every parallel loop in FELT: thread-count control and for_each_batch (oneTBB underneath).
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>

#include "util/progress.h"

namespace felt {

// 0 restores the default (all cores). Results never depend on the count.
void set_thread_count(int threads);
int thread_count();

// State each thread keeps across the batches it runs (an evaluator, scratch buffers),
// built on first use by the thread; iterate it afterwards to gather statistics.
template <class T>
using PerThread = tbb::enumerable_thread_specific<T>;

// Runs body(state, begin, end) for the batches [0, size), [size, 2 size), ... of
// [0, count), on all cores, advancing `progress` (if any) once per batch. Batches are
// fixed slices of the index range whatever the thread count, and a body writes only
// what its own indices own, so results are bit-identical for any number of threads.
template <class T, class Body>
void for_each_batch(int64_t count, int64_t size, PerThread<T>& state, Body&& body, Progress* progress = nullptr) {
  if (count <= 0) return;
  const int64_t batches = (count + size - 1) / size;
  tbb::parallel_for(tbb::blocked_range<int64_t>(0, batches), [&](const tbb::blocked_range<int64_t>& r) {
    T& local = state.local();
    for (int64_t b = r.begin(); b != r.end(); ++b) {
      body(local, b * size, std::min(count, (b + 1) * size));
      if (progress) progress->advance();
    }
  });
}

}  // namespace felt
