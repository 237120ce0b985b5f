// A process-wide tbb::global_control, replaced whenever the thread count changes.
#include "util/parallel.h"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <memory>
#include <mutex>

namespace felt {

namespace {
std::mutex g_threads_mutex;
std::unique_ptr<tbb::global_control> g_control;
int g_threads = 0;
}  // namespace

void set_thread_count(int threads) {
  std::lock_guard<std::mutex> lock(g_threads_mutex);
  g_control.reset();
  g_threads = threads > 0 ? threads : 0;
  if (g_threads > 0)
    g_control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, size_t(g_threads));
}

int thread_count() {
  std::lock_guard<std::mutex> lock(g_threads_mutex);
  return g_threads > 0 ? g_threads : tbb::info::default_concurrency();
}

}  // namespace felt
