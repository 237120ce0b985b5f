// Memory limit lookup and the pre-allocation check.
#include "util/memory_limit.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>

#include "util/error.h"

namespace felt {

namespace {

std::atomic<uint64_t> g_override{0};

uint64_t parse_size(const char* s) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || !(v > 0)) return 0;
  double mult = 1;
  switch (*end) {
    case 'k': case 'K': mult = 1024.0; break;
    case 'm': case 'M': mult = 1024.0 * 1024; break;
    case 'g': case 'G': mult = 1024.0 * 1024 * 1024; break;
    case 't': case 'T': mult = 1024.0 * 1024 * 1024 * 1024; break;
    default: break;
  }
  return uint64_t(v * mult);
}

uint64_t default_limit() {
  if (const char* env = std::getenv("FELT_MEMORY_LIMIT"))
    if (uint64_t v = parse_size(env)) return v;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) return uint64_t(double(pages) * double(page) * 0.8);
  return uint64_t(4) << 30;
}

}  // namespace

uint64_t memory_limit_bytes() {
  const uint64_t o = g_override.load();
  if (o) return o;
  static const uint64_t def = default_limit();
  return def;
}

void set_memory_limit_bytes(uint64_t bytes) { g_override.store(bytes); }

std::string format_bytes(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.2f %s", bytes, units[u]);
  return buf;
}

void check_allocation(double bytes, const std::string& what) {
  const double limit = double(memory_limit_bytes());
  if (bytes > limit)
    throw Error(what + " needs " + format_bytes(bytes) + ", more than the memory limit of " +
                format_bytes(limit) + " (set FELT_MEMORY_LIMIT to change it)");
}

}  // namespace felt
