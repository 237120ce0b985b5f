// Shared noise sources: permutation tables by seed, and dispatch to the kernels.
#include "noise/noise_source.h"

#include <cmath>
#include <map>
#include <mutex>
#include <utility>

#include "math/hash_rng.h"
#include "noise/perlin.h"
#include "noise/worley.h"

namespace felt {

NoiseSource::NoiseSource(NoiseKind kind, uint32_t seed) : kind_(kind), seed_(seed) {
  perm_ = perlin_reference_permutation();
  if (seed != 0) {
    // Fisher-Yates shuffle of Perlin's table driven by a counter-based hash.
    std::array<uint8_t, 256> p{};
    for (int i = 0; i < 256; ++i) p[size_t(i)] = perm_[size_t(i)];
    for (uint32_t i = 255; i > 0; --i) {
      const uint32_t j = hash32(seed, i) % (i + 1);
      std::swap(p[i], p[j]);
    }
    for (int i = 0; i < 512; ++i) perm_[size_t(i)] = p[size_t(i & 255)];
  }
  perm_pairs_ = perlin_pairs(perm_);
}

std::shared_ptr<const NoiseSource> NoiseSource::get(NoiseKind kind, uint32_t seed) {
  static std::mutex mutex;
  static auto* sources = new std::map<std::pair<int, uint32_t>, std::shared_ptr<const NoiseSource>>;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = (*sources)[{int(kind), seed}];
  if (!slot) slot = std::make_shared<const NoiseSource>(kind, seed);
  return slot;
}

std::string NoiseSource::describe() const {
  return std::string(kind_ == NoiseKind::Perlin ? "perlin" : "worley") + " seed " + std::to_string(seed_);
}

void NoiseSource::eval(float x, float y, float z, int order, float* out) const {
  switch (kind_) {
    case NoiseKind::Perlin: perlin_noise(perm_, x, y, z, order, out); return;
    case NoiseKind::Worley: worley_noise(seed_, x, y, z, order, out); return;
  }
}

void NoiseSource::eval(int order, const float* x, const float* y, const float* z, size_t n, float* const* out) const {
  const int k = leaf_output_count(1, order);
  float tmp[10];
  if (kind_ == NoiseKind::Perlin) {  // values and gradients at SIMD width (the same bits)
    perlin_noise_batch(perm_, perm_pairs_, x, y, z, n, out[0]);
    if (order == 0) return;
    if (order == 1) return perlin_gradient_batch(perm_, perm_pairs_, x, y, z, n, out[1], out[2], out[3]);
    for (size_t i = 0; i < n; ++i) {  // the Hessian, point by point
      perlin_derivatives(perm_, x[i], y[i], z[i], order, tmp);
      for (int s = 1; s < k; ++s) out[s][i] = tmp[s];
    }
    return;
  }
  // Worley: values and gradients eight lanes at a time (the same bits), the rest and the
  // Hessian point by point.
  const size_t done = worley_noise_batch_avx2(seed_, order, x, y, z, n, out);
  for (size_t i = done; i < n; ++i) {
    eval(x[i], y[i], z[i], order, tmp);
    for (int s = 0; s < k; ++s) out[s][i] = tmp[s];
  }
}

void NoiseSource::bounds(const Bound& x, const Bound& y, const Bound& z, Bound* out) const {
  // Both noises are 0 at a position that is not finite (perlin_noise, worley_noise), so
  // neither is ever NaN, whatever its position's bounds.
  out[0] = {Interval(lower_bound(), upper_bound()), false};
  const auto unbounded = [](const Bound& b) { return b.nan || std::isinf(b.v.lo) || std::isinf(b.v.hi); };
  if (kind_ == NoiseKind::Perlin && !(unbounded(x) || unbounded(y) || unbounded(z))) {
    const float lo[3] = {x.v.lo, y.v.lo, z.v.lo}, hi[3] = {x.v.hi, y.v.hi, z.v.hi};
    perlin_bounds(perm_, lo, hi, out[0].v.lo, out[0].v.hi);
  }
}

float NoiseSource::lower_bound() const {
  switch (kind_) {
    case NoiseKind::Perlin: return -1.05f;
    case NoiseKind::Worley: return 0.0f;
  }
  return 0;
}

float NoiseSource::upper_bound() const {
  switch (kind_) {
    case NoiseKind::Perlin: return 1.05f;
    case NoiseKind::Worley: return 1.7321f;
  }
  return 0;
}

}  // namespace felt
