// A noise function of position with exact first and second derivatives.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

namespace felt {

enum class NoiseKind : unsigned char {
  Perlin,  // Perlin's improved noise (SIGGRAPH 2002), range about [-1, 1]
  Worley,  // distance to the nearest feature point (cellular noise, F1), range [0, sqrt(3)]
};

// Derivative orders a kernel returns, packed in one output array:
// [value] for order 0; + [dx, dy, dz] for order 1; + [xx, xy, xz, yy, yz, zz] for order 2.
constexpr int noise_output_count(int order) { return order == 0 ? 1 : (order == 1 ? 4 : 10); }

class NoiseSource {
 public:
  // Sources are shared: equal (kind, seed) give the same object, so equal noise fields
  // are one graph node.
  static std::shared_ptr<const NoiseSource> get(NoiseKind kind, uint32_t seed);

  NoiseKind kind() const { return kind_; }
  uint32_t seed() const { return seed_; }
  std::string describe() const;

  // Writes noise_output_count(order) values at (x, y, z).
  void eval(float x, float y, float z, int order, float* out) const;
  // Guaranteed bounds of the value.
  float lower_bound() const;
  float upper_bound() const;

  // Perlin's permutation, doubled to avoid wrapping (seed 0 is Perlin's own table).
  const std::array<uint8_t, 512>& permutation() const { return perm_; }

  NoiseSource(NoiseKind kind, uint32_t seed);

 private:
  NoiseKind kind_;
  uint32_t seed_;
  std::array<uint8_t, 512> perm_{};
};

}  // namespace felt
