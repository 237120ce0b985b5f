// Step sampling and the next occupied step.
#include "render/step_sampling.h"

#include <algorithm>
#include <cmath>

#include "math/hash_rng.h"

namespace felt {

StepSampler::StepSampler(Sampling mode, int samples, uint32_t seed)
    : mode_(mode),
      samples_((mode == Sampling::Jittered || mode == Sampling::Subdivide) ? std::max(1, samples) : 1),
      per_step_(mode == Sampling::Constant   ? 1
                : mode == Sampling::Linear   ? 2
                : mode == Sampling::Jittered ? 1 + samples_
                                             : samples_),
      seed_(seed) {}

void StepSampler::offsets(int px, int py, int k, float* off, float* len) const {
  const uint32_t pixel = uint32_t(py * 65536 + px);
  switch (mode_) {
    case Sampling::Constant:
      off[0] = 0;
      len[0] = 1;
      return;
    case Sampling::Linear:
      off[0] = 0;
      off[1] = 1;
      return;
    case Sampling::Jittered:
      off[0] = 0;
      for (int j = 0; j < samples_; ++j) off[1 + j] = unit_float(hash32(seed_, pixel, uint32_t(k), uint32_t(j)));
      return;
    case Sampling::Subdivide: {
      off[0] = 0;
      for (int j = 1; j < samples_; ++j) off[j] = unit_float(hash32(seed_, pixel, uint32_t(k), uint32_t(j)));
      std::sort(off + 1, off + samples_);
      for (int j = 0; j < samples_; ++j) len[j] = (j + 1 < samples_ ? off[j + 1] : 1.0f) - off[j];
      return;
    }
  }
}

}  // namespace felt
