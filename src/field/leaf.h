// The leaf interface (after libfive's Oracle): everything in a field graph that is not
// arithmetic — noise, cache samples, and later particle kernels, FFT-projected grids or
// JIT code — evaluates itself behind it. Evaluators hold no leaf-specific code, and a new
// kind of leaf touches its own folder only.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "math/interval.h"

namespace felt {

// Outputs of a leaf of C components evaluated with derivatives up to `order`, packed:
// the values [0, C); then for order >= 1 the gradient, d value_j / d x_i at C + 3i + j
// (so a vector leaf's order-1 outputs are its row-major grad matrix); then for order 2
// (scalar leaves only) the Hessian's xx, xy, xz, yy, yz, zz at 4..9.
constexpr int leaf_output_count(int components, int order) {
  return order == 0 ? components : (order == 1 ? 4 * components : 10);
}

class Leaf {
 public:
  virtual ~Leaf() = default;

  // 1 for a scalar leaf, 3 for a vector leaf.
  virtual int components() const = 0;
  // The highest derivative order eval() computes exactly: 1 for a cache's interpolant,
  // 2 for noise (never above 1 for vector leaves). The derivative pass takes central
  // differences of that order, with step difference_step(), beyond it.
  virtual int max_order() const = 0;
  virtual float difference_step() const = 0;

  // Writes leaf_output_count(components(), order) arrays of n floats: out[k][i] is
  // output k at point i. Points are independent, so any batching gives the same bits.
  virtual void eval(int order, const float* x, const float* y, const float* z, size_t n, float* const* out) const = 0;
  // Bounds of each value component (the order-0 outputs) over the box x * y * z, whose
  // bounds may be infinite or flagged NaN; out has components() entries.
  virtual void bounds(const Bound& x, const Bound& y, const Bound& z, Bound* out) const = 0;

  // One line for FELT_DUMP and messages: "perlin seed 3", "cache 64x64x64 ..., cubic".
  virtual std::string describe() const = 0;
  // Structural identity, so equal leaves make one graph node and share one evaluation.
  virtual bool same_as(const Leaf& other) const = 0;
  virtual size_t hash() const = 0;
};

using LeafRef = std::shared_ptr<const Leaf>;

}  // namespace felt
