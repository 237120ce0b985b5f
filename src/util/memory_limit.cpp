// Memory limit lookup and the pre-allocation check.
#include "util/memory_limit.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "util/error.h"

namespace felt {

namespace {

std::atomic<uint64_t> g_override{0};

// "8G", "512M", "1.5g", "4096": a number > 0 and at most one unit letter (K, M, G, T);
// 0 for anything else.
uint64_t parse_size(const char* s) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || !(v > 0)) return 0;
  double mult = 1;
  switch (*end) {
    case 'k':
    case 'K': mult = 1024.0; break;
    case 'm':
    case 'M': mult = 1024.0 * 1024; break;
    case 'g':
    case 'G': mult = 1024.0 * 1024 * 1024; break;
    case 't':
    case 'T': mult = 1024.0 * 1024 * 1024 * 1024; break;
    default: --end; break;
  }
  if (end[1] != 0 || !(v * mult < 0x1p62)) return 0;
  return uint64_t(v * mult);
}

// FELT_MEMORY_LIMIT's value, or 0 (saying so once) when it is set to something else.
uint64_t environment_limit() {
  const char* env = std::getenv("FELT_MEMORY_LIMIT");
  if (!env) return 0;
  const uint64_t v = parse_size(env);
  if (!v)
    std::fprintf(stderr, "felt: warning: FELT_MEMORY_LIMIT='%s' is not a size like 8G or 512M (> 0); it is ignored\n",
                 env);
  return v;
}

}  // namespace

bool memory_limit_from_environment() {
  const char* env = std::getenv("FELT_MEMORY_LIMIT");
  return env && parse_size(env) != 0;
}

namespace {

std::string read_small_file(const std::string& path) {
  std::ifstream f(path);
  std::string text, line;
  while (text.size() < 65536 && std::getline(f, line)) text += line + "\n";
  return text;
}

// A limit file's value: "max" or a sentinel of 2^60 and above (cgroup v1's "none") is 0.
uint64_t parse_limit(const std::string& text) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (end == text.c_str() || v >= (1ull << 60)) return 0;
  return v;
}

uint64_t tighter(uint64_t a, uint64_t b) { return a == 0 ? b : b == 0 ? a : std::min(a, b); }

uint64_t default_limit() {
  if (const uint64_t v = environment_limit()) return v;
  uint64_t limit = 0;
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) limit = uint64_t(pages) * uint64_t(page);
  for (int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    rlimit r{};
    if (getrlimit(resource, &r) == 0 && r.rlim_cur != RLIM_INFINITY) limit = tighter(limit, uint64_t(r.rlim_cur));
  }
  limit = tighter(limit, cgroup_memory_limit("/sys/fs/cgroup", read_small_file("/proc/self/cgroup")));
  return limit ? uint64_t(double(limit) * 0.8) : uint64_t(4) << 30;
}

}  // namespace

uint64_t cgroup_memory_limit(const std::string& root, const std::string& proc_self_cgroup) {
  uint64_t limit = 0;
  std::istringstream lines(proc_self_cgroup);
  std::string line;
  while (std::getline(lines, line)) {
    // "0::/path" (v2, memory.max) or "N:a,memory,b:/path" (v1, memory/memory.limit_in_bytes).
    const size_t c1 = line.find(':'), c2 = c1 == std::string::npos ? c1 : line.find(':', c1 + 1);
    if (c2 == std::string::npos) continue;
    const std::string controllers = "," + line.substr(c1 + 1, c2 - c1 - 1) + ",";
    std::string dir = line.substr(c2 + 1);
    const bool v2 = controllers == ",,";
    if (!v2 && controllers.find(",memory,") == std::string::npos) continue;
    const std::string base = v2 ? root : root + "/memory";
    const std::string file = v2 ? "/memory.max" : "/memory.limit_in_bytes";
    // A group is bounded by each of its ancestors; in a container the path may not exist
    // below the mount (namespaced), so the mount's own root is read too.
    for (;;) {
      limit = tighter(limit, parse_limit(read_small_file(base + dir + file)));
      if (dir.empty() || dir == "/") break;
      dir = dir.substr(0, dir.rfind('/'));
    }
  }
  return limit;
}

uint64_t memory_limit_bytes() {
  const uint64_t o = g_override.load();
  if (o) return o;
  static const uint64_t def = default_limit();
  return def;
}

uint64_t set_memory_limit_bytes(uint64_t bytes) { return g_override.exchange(bytes); }

std::string format_bytes(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) {
    bytes /= 1024;
    ++u;
  }
  char buf[64];
  if (bytes >= 1024) std::snprintf(buf, sizeof buf, "%.1e %s", bytes, units[u]);  // beyond any machine
  else std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.2f %s", bytes, units[u]);
  return buf;
}

void check_allocation(double bytes, const std::string& what) {
  const double limit = double(memory_limit_bytes());
  if (bytes > limit)
    throw Error(what + " needs " + format_bytes(bytes) + ", more than the memory limit of " + format_bytes(limit) +
                " (set FELT_MEMORY_LIMIT to change it)");
}

}  // namespace felt
