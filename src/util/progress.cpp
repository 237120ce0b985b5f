// Progress bars: one line, redrawn in place when the whole-percent value changes.
#include "util/progress.h"

#include <unistd.h>

#include <cstdio>

namespace felt {

namespace {
std::atomic<bool> g_enabled{false};
}

void set_progress_enabled(bool enabled) { g_enabled = enabled; }
bool progress_enabled() { return g_enabled; }

Progress::Progress(std::string label, int64_t total, bool enabled)
    : label_(std::move(label)), total_(total > 0 ? total : 1), enabled_(enabled && isatty(2)), start_(Clock::now()) {}

Progress::~Progress() {
  if (drawn_) std::fprintf(stderr, "\n");
}

void Progress::advance(int64_t units) {
  const int64_t d = done_ += units;
  if (!enabled_) return;
  const int pct = int(d * 100 / total_);
  if (pct == shown_.load(std::memory_order_relaxed)) return;
  // Short work never draws: the bar would only flicker.
  if (!drawn_ && Clock::now() - start_ < std::chrono::milliseconds(500)) return;
  std::lock_guard<std::mutex> lock(draw_);
  if (pct <= shown_) return;
  shown_ = pct;
  drawn_ = true;
  const int bar = pct * 40 / 100;
  const std::string note = note_ ? note_() : std::string();
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%%s%s\x1b[K", label_.c_str(), bar,
               "########################################", 40 - bar, "", pct, note.empty() ? "" : "  ", note.c_str());
  std::fflush(stderr);
}

}  // namespace felt
