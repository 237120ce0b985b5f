// Thread-count control for every parallel loop in FELT (oneTBB underneath).
#pragma once

namespace felt {

// 0 restores the default (all cores). Results never depend on the count.
void set_thread_count(int threads);
int thread_count();

}  // namespace felt
