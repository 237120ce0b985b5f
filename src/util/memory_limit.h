// The allocation limit checked before any large grid is allocated.
#pragma once

#include <cstdint>
#include <string>

namespace felt {

// Bytes a single allocation may take: FELT_MEMORY_LIMIT (e.g. "8G", "512M") if set,
// else 80% of physical memory.
uint64_t memory_limit_bytes();
void set_memory_limit_bytes(uint64_t bytes);  // 0 restores the default

// "1.50 GiB", "12.0 MiB", ...
std::string format_bytes(double bytes);

// Throws felt::Error naming `what` and the size when `bytes` exceeds the limit.
void check_allocation(double bytes, const std::string& what);

}  // namespace felt
