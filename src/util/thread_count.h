// How many threads FELT's parallel loops use (util/parallel.h runs them).
#pragma once

namespace felt {

// 0 restores the default (all cores). Results never depend on the count.
void set_thread_count(int threads);
int thread_count();

}  // namespace felt
