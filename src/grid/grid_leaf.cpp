// GridLeaf: sampling and bounds of a grid, behind the leaf interface.
#include "grid/grid_leaf.h"

#include <algorithm>

#include "grid/grid_bounds.h"
#include "grid/sampler.h"
#include "util/error.h"

namespace felt {

GridLeaf::GridLeaf(GridRef grid, Interpolation interpolation) : grid_(std::move(grid)), interpolation_(interpolation) {
  FELT_ASSERT(grid_ != nullptr);
}

float GridLeaf::difference_step() const {
  const Vec3 h = grid_->domain().cell_size();
  return std::min({h.x, h.y, h.z});
}

void GridLeaf::eval(int order, const float* x, const float* y, const float* z, size_t n, float* const* out) const {
  sample_grid(*grid_, interpolation_, order, x, y, z, n, out);
}

void GridLeaf::bounds(const Bound& x, const Bound& y, const Bound& z, Bound* out) const {
  // A NaN position reads NaN (sample_grid); the other positions are those of the box.
  const bool nan_position = x.nan || y.nan || z.nan;
  for (int c = 0; c < grid_->components(); ++c) {
    bool nan = false;
    out[c].v = grid_value_bounds(*grid_, interpolation_, c, x.v, y.v, z.v, nan);
    out[c].nan = nan || nan_position;
  }
}

std::string GridLeaf::describe() const {
  return "cache " + grid_->domain().describe() + (interpolation_ == Interpolation::Cubic ? ", cubic" : ", linear");
}

bool GridLeaf::same_as(const Leaf& other) const {
  const auto* g = dynamic_cast<const GridLeaf*>(&other);
  return g && g->grid_ == grid_ && g->interpolation_ == interpolation_;
}

size_t GridLeaf::hash() const { return std::hash<const void*>()(grid_.get()) * 3 + size_t(interpolation_); }

const GridRef* grid_on_cells(const Field& f, const Domain& domain) {
  if (!f.valid() || f.node()->op() != FieldOp::Leaf || f.node()->payload().index != 0) return nullptr;
  const auto* leaf = dynamic_cast<const GridLeaf*>(f.node()->payload().leaf.get());
  if (!leaf) return nullptr;
  const Domain& d = leaf->grid()->domain();
  const bool same = d.cells() == domain.cells() && d.origin() == domain.origin() && d.lengths() == domain.lengths() &&
                    d.orientation() == domain.orientation();
  return same ? &leaf->grid() : nullptr;
}

}  // namespace felt
