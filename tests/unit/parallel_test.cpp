// for_each_batch, the one parallel loop: fixed batches whatever the thread count, every
// index once, per-thread state reused across batches.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "util/parallel.h"

namespace felt {
namespace {

struct Scratch {
  int batches = 0;
};

TEST(ForEachBatch, FixedBatchesCoverEveryIndexOnceOnAnyThreadCount) {
  const int64_t count = 1003, size = 64;
  for (int threads : {1, 2, 3, 16}) {
    set_thread_count(threads);
    std::vector<int> seen(size_t(count), 0);
    std::vector<int64_t> ends(size_t((count + size - 1) / size), -1);
    PerThread<Scratch> scratch;
    for_each_batch(count, size, scratch, [&](Scratch& s, int64_t begin, int64_t end) {
      ASSERT_EQ(begin % size, 0);
      ends[size_t(begin / size)] = end;
      for (int64_t i = begin; i < end; ++i) ++seen[size_t(i)];
      ++s.batches;
    });
    for (int64_t i = 0; i < count; ++i) ASSERT_EQ(seen[size_t(i)], 1) << i << " with " << threads << " threads";
    for (size_t b = 0; b < ends.size(); ++b) EXPECT_EQ(ends[b], std::min<int64_t>(count, int64_t(b + 1) * size));
    int total = 0, states = 0;
    for (const Scratch& s : scratch) total += s.batches, ++states;
    EXPECT_EQ(total, int(ends.size()));
    EXPECT_LE(states, threads);  // one state per thread that ran, reused across batches
  }
  set_thread_count(0);
}

TEST(ForEachBatch, EmptyRangeRunsNothingAndProgressCountsBatches) {
  PerThread<Scratch> scratch;
  std::atomic<int> calls{0};
  for_each_batch(0, 8, scratch, [&](Scratch&, int64_t, int64_t) { ++calls; });
  EXPECT_EQ(calls.load(), 0);
  Progress progress("test", 5, false);
  for_each_batch(
      33, 8, scratch, [&](Scratch&, int64_t, int64_t) { ++calls; }, &progress);
  EXPECT_EQ(calls.load(), 5);
}

}  // namespace
}  // namespace felt
