// The allocation limit checked before any large grid is allocated.
#pragma once

#include <cstdint>
#include <string>

namespace felt {

// Bytes a single allocation may take: FELT_MEMORY_LIMIT (e.g. "8G", "512M") if set,
// else 80% of the memory the process may really use: the least of physical memory, the
// address-space and data rlimits, and the memory limits of its cgroup and its ancestors.
uint64_t memory_limit_bytes();
// Whether FELT_MEMORY_LIMIT sets the limit: set to a size (an invalid value is warned
// about and ignored, so it does not count).
bool memory_limit_from_environment();
// Sets the limit (0 restores the default); returns the setting it replaced.
uint64_t set_memory_limit_bytes(uint64_t bytes);

// A limit in force while it lives (a sandboxed run's), then the one before it; with
// `active` false it changes nothing.
class MemoryLimitScope {
 public:
  MemoryLimitScope(uint64_t bytes, bool active)
      : active_(active), previous_(active ? set_memory_limit_bytes(bytes) : 0) {}
  ~MemoryLimitScope() {
    if (active_) set_memory_limit_bytes(previous_);
  }
  MemoryLimitScope(const MemoryLimitScope&) = delete;
  MemoryLimitScope& operator=(const MemoryLimitScope&) = delete;

 private:
  bool active_;
  uint64_t previous_;
};

// The tightest cgroup (v1 or v2) memory limit along the groups `proc_self_cgroup` (the
// text of /proc/self/cgroup) names under the mount `root`; 0 if none is set.
uint64_t cgroup_memory_limit(const std::string& root, const std::string& proc_self_cgroup);

// "1.50 GiB", "12.0 MiB", ...
std::string format_bytes(double bytes);

// Throws felt::Error naming `what` and the size when `bytes` exceeds the limit.
void check_allocation(double bytes, const std::string& what);

}  // namespace felt
