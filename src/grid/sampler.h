// Interpolated sampling of dense grids, with the interpolant's exact gradient.
#pragma once

#include <cstddef>

#include "grid/grid_data.h"
#include "grid/interpolation.h"

namespace felt {

// For each of n points writes the grid's components (order 0), or the components and
// then their world-space gradients (order 1): out[c] for component c, and
// out[C + 3 i + j] = d value_j / d x_i with C components (for a scalar grid, out[1 + i]).
//
// Linear is trilinear between cell centres; Cubic is Catmull-Rom (interpolating, C1).
// Inside the half cell between the outermost centres and the domain boundary the value
// is held constant (zero derivative across it); outside the domain it is the
// background. A periodic grid has neither: it wraps, and interpolates across the seam
// between its last and first cells. An extrapolating grid continues beyond its outermost
// centres as the interpolant's first-order expansion about the nearest point of their
// hull (Catmull-Rom with linear ghost cells), so an affine field cached reads back
// exactly everywhere. A NaN position reads NaN (values and gradients) whatever the
// outside, as arithmetic on it would; an infinitely far one reads the background.
void sample_grid(const GridData& grid, Interpolation interpolation, int order, const float* x, const float* y,
                 const float* z, size_t n, float* const* out);

}  // namespace felt
