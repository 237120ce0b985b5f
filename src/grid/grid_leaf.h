// A grid read as a field: the leaf that interpolates a GridData (cacheread, fftnoise,
// meshlevelset, ...).
#pragma once

#include "field/field.h"
#include "field/leaf.h"
#include "grid/grid_data.h"
#include "grid/interpolation.h"

namespace felt {

class GridLeaf final : public Leaf {
 public:
  GridLeaf(GridRef grid, Interpolation interpolation);

  const GridRef& grid() const { return grid_; }
  Interpolation interpolation() const { return interpolation_; }

  int components() const override { return grid_->components(); }
  // The interpolant's own gradient is exact; second derivatives are central
  // differences of it over the finest cell size.
  int max_order() const override { return 1; }
  float difference_step() const override;
  void eval(int order, const float* x, const float* y, const float* z, size_t n, float* const* out) const override;
  void bounds(const Bound& x, const Bound& y, const Bound& z, Bound* out) const override;
  std::string describe() const override;
  bool same_as(const Leaf& other) const override;
  size_t hash() const override;

 private:
  GridRef grid_;
  Interpolation interpolation_;
};

// The grid that `f` reads, if `f` is a grid leaf (its value, not a derivative) on exactly
// the cells of `domain`: sampled at those cell centres it gives the grid's values, so
// consumers (cachewrite, fftdivfree) take them as they are. Null otherwise.
const GridRef* grid_on_cells(const Field& f, const Domain& domain);

}  // namespace felt
