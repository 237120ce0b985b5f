// A noise function of position with exact first and second derivatives: a field leaf.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "field/leaf.h"

namespace felt {

enum class NoiseKind : unsigned char {
  Perlin,  // Perlin's improved noise (SIGGRAPH 2002), range about [-1, 1]
  Worley,  // distance to the nearest feature point (cellular noise, F1), range [0, sqrt(3)]
};

// Step of the central differences taken past the Hessian, in noise-lattice units.
inline constexpr float kNoiseDifferenceStep = 1e-3f;

class NoiseSource final : public Leaf {
 public:
  // Sources are shared: equal (kind, seed) give the same object, so equal noise fields
  // are one graph node.
  static std::shared_ptr<const NoiseSource> get(NoiseKind kind, uint32_t seed);

  NoiseKind kind() const { return kind_; }
  uint32_t seed() const { return seed_; }

  // Writes leaf_output_count(1, order) values at (x, y, z): value, gradient, Hessian.
  void eval(float x, float y, float z, int order, float* out) const;
  // Guaranteed bounds of the value anywhere.
  float lower_bound() const;
  float upper_bound() const;

  // Perlin's permutation, doubled to avoid wrapping (seed 0 is Perlin's own table).
  const std::array<uint8_t, 512>& permutation() const { return perm_; }

  // The leaf interface.
  int components() const override { return 1; }
  int max_order() const override { return 2; }
  float difference_step() const override { return kNoiseDifferenceStep; }
  void eval(int order, const float* x, const float* y, const float* z, size_t n, float* const* out) const override;
  // The global bounds; for Perlin noise over a small box, its bounds over the lattice
  // cells the box touches.
  void bounds(const Bound& x, const Bound& y, const Bound& z, Bound* out) const override;
  std::string describe() const override;
  bool same_as(const Leaf& other) const override { return this == &other; }  // interned
  size_t hash() const override { return std::hash<const void*>()(this); }

  NoiseSource(NoiseKind kind, uint32_t seed);

 private:
  NoiseKind kind_;
  uint32_t seed_;
  std::array<uint8_t, 512> perm_{};
  std::array<int32_t, 512> perm_pairs_{};  // perlin_pairs(perm_), for the batch kernel's gathers
};

}  // namespace felt
