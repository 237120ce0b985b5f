// The one lock around FFTW's planner, which is not thread-safe (executing plans is).
#pragma once

#include <mutex>

namespace felt {

// Every fftwf_plan_* and fftwf_destroy_plan call in FELT holds this mutex.
inline std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace felt
