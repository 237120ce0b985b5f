// Progress bars on stderr for long parallel work (renders, cachewrite), shown only when
// stderr is a terminal, the program asked for them, and the work outlasts half a second.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>

namespace felt {

// Off by default, so the library stays quiet; the felt CLI turns it on.
void set_progress_enabled(bool enabled);
bool progress_enabled();

class Progress {
 public:
  // `label` names the work ("render", "cachewrite"); `total` is its count of units.
  Progress(std::string label, int64_t total, bool enabled = progress_enabled());
  ~Progress();  // ends the bar's line if one was drawn
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Thread-safe; cheap when the percentage has not changed.
  void advance(int64_t units = 1);
  // Text drawn after the percentage, asked for at each redraw (the render's samples and
  // noise so far); thread-safe itself, as any thread may redraw.
  void set_note(std::function<std::string()> note) { note_ = std::move(note); }

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  int64_t total_;
  bool enabled_;
  Clock::time_point start_;
  std::atomic<int64_t> done_{0};
  std::atomic<int> shown_{-1};
  std::function<std::string()> note_;
  std::mutex draw_;
  bool drawn_ = false;
};

}  // namespace felt
