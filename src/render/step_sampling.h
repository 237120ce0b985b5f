// Where the points of a march step lie (appendix A.0.2: constant, linear, jittered and
// subdivided sampling), and which step of a ray comes next when empty space is skipped.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "render/empty_space.h"
#include "render/render_settings.h"

namespace felt {

class StepSampler {
 public:
  // Render settings allow at most 256 samples, so a step has at most 1 + 256 points.
  static constexpr int kMostPoints = 257;

  StepSampler(Sampling mode, int samples, uint32_t seed);

  Sampling mode() const { return mode_; }
  // Random points of a jittered or subdivided step (1 for the others).
  int samples() const { return samples_; }
  // Points evaluated per step: Constant 1; Linear 2 (both ends); Jittered 1 + samples
  // (colour at the start, then the densities); Subdivide `samples` (sub-step starts).
  int points_per_step() const { return per_step_; }
  // Whether point j of a step is where colour and light are evaluated.
  bool colour_point(int j) const { return mode_ == Sampling::Subdivide || j == 0; }

  // The points of step k of pixel (px, py), as fractions of the step, and for Subdivide
  // the length of each sub-step (as a fraction). Random numbers are hashes of (seed,
  // pixel, step, sample): the same for any thread count.
  void offsets(int px, int py, int k, float* off, float* len) const;

 private:
  Sampling mode_;
  int samples_, per_step_;
  uint32_t seed_;
};

// Moves a march to its next step (k, from `start` = t0 + k ds) whose segment meets an
// occupied span, skipping spans that end before it; false when none is left. The
// spans [span, end) are sorted; without skipping (`spans` null) every step is next.
// (Inline: it runs once per ray and step.)
inline bool next_occupied_step(const EmptySpace::Span* spans, uint32_t& span, uint32_t end, float t0, float t1,
                               float ds, int& k) {
  for (;;) {
    const float start = t0 + float(k) * ds;
    if (start >= t1) return false;
    if (!spans) return true;
    const float stop = std::min(start + ds, t1);
    while (span < end && spans[span].end < start) ++span;
    if (span == end) return false;
    if (spans[span].begin <= stop) return true;
    k = std::max(k + 1, int(std::floor((spans[span].begin - t0) / ds)));
  }
}

}  // namespace felt
