// Evaluating a compiled field at the cell centres of a domain, a batch of lanes at a time:
// the loop that cachewrite, integral and fftdivfree's planes share.
#pragma once

#include <algorithm>
#include <cstdint>

#include "field/eval_batch.h"
#include "field/evaluator.h"
#include "math/domain.h"

namespace felt {

// Evaluates `ev` at the centres of cells [first, first + count) of `domain` (cells
// numbered x fastest), BatchEvaluator::kLanes at a time, calling
// consume(first cell of the batch, cells in it, values per output component, x, y, z).
template <class Consume>
void eval_cell_centres(PointEvaluator& ev, const Domain& domain, int64_t first, int64_t count, Consume&& consume) {
  constexpr int64_t kLanes = int64_t(BatchEvaluator::kLanes);
  const int64_t nx = domain.cells()[0], ny = domain.cells()[1];
  float xs[kLanes] = {}, ys[kLanes] = {}, zs[kLanes] = {},
        vals[3][kLanes] = {};  // = {}: for GCC 12's -Wmaybe-uninitialized
  float* outs[3] = {vals[0], vals[1], vals[2]};
  for (int64_t begin = first; begin < first + count; begin += kLanes) {
    const int64_t m = std::min(kLanes, first + count - begin);
    for (int64_t q = 0; q < m; ++q) {
      const int64_t cell = begin + q;
      const Vec3 p = domain.cell_center(cell % nx, (cell / nx) % ny, cell / (nx * ny));
      xs[q] = p.x;
      ys[q] = p.y;
      zs[q] = p.z;
    }
    ev.eval(xs, ys, zs, size_t(m), outs);
    consume(begin, m, static_cast<float* const*>(outs), xs, ys, zs);
  }
}

}  // namespace felt
