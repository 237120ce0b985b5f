// Dense grid allocation with the memory-limit check.
#include "grid/grid_data.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"
#include "util/memory_limit.h"

namespace felt {

GridData::GridData(const Domain& domain, int components, float background)
    : domain_(domain), components_(components), background_(background),
      to_index_(domain.world_to_index()) {
  FELT_ASSERT(components == 1 || components == 3 || components == 9);
  const double count = double(domain.cell_count()) * components;
  const char* kind = components == 1 ? "scalarcache" : (components == 3 ? "vectorcache" : "matrixcache");
  check_allocation(count * sizeof(float), std::string("a ") + kind + " over " + domain.describe());
  values_.assign(size_t(count), background);
}

const GridData::Bricks& GridData::bricks() const {
  std::call_once(bricks_once_, [this] {
    Bricks& b = bricks_;
    b.nx = (nx() + kBrick - 1) / kBrick;
    b.ny = (ny() + kBrick - 1) / kBrick;
    b.nz = (nz() + kBrick - 1) / kBrick;
    const size_t n = size_t(b.nx * b.ny * b.nz * components_);
    b.lo.assign(n, INFINITY);
    b.hi.assign(n, -INFINITY);
    for (int64_t k = 0; k < nz(); ++k)
      for (int64_t j = 0; j < ny(); ++j) {
        const int64_t row = ((k / kBrick) * b.ny + j / kBrick) * b.nx;
        for (int64_t i = 0; i < nx(); ++i) {
          const size_t brick = size_t((row + i / kBrick) * components_);
          const float* v = values_.data() + offset(i, j, k);
          for (int c = 0; c < components_; ++c) {
            if (std::isnan(v[c])) b.has_nan = true;
            b.lo[brick + size_t(c)] = std::min(b.lo[brick + size_t(c)], v[c]);  // NaN loses
            b.hi[brick + size_t(c)] = std::max(b.hi[brick + size_t(c)], v[c]);
          }
        }
      }
    b.all_lo.assign(size_t(components_), INFINITY);
    b.all_hi.assign(size_t(components_), -INFINITY);
    for (size_t i = 0; i < b.lo.size(); ++i) {
      const size_t c = i % size_t(components_);
      b.all_lo[c] = std::min(b.all_lo[c], b.lo[i]);
      b.all_hi[c] = std::max(b.all_hi[c], b.hi[i]);
    }
  });
  return bricks_;
}

}  // namespace felt
