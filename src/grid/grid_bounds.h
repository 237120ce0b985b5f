// Guaranteed bounds of a grid's interpolated values over a box of world positions.
#pragma once

#include "grid/grid_data.h"
#include "grid/interpolation.h"
#include "math/interval.h"

namespace felt {

// Bounds of component `c` of the interpolant (as sample_grid reads it) at every point of
// the box x * y * z, from the grid's brick minima and maxima: the background joins in
// where the box leaves the domain (or has infinite or NaN corners). Cubic reads are
// bounded by the Bernstein coefficients of the patches the box meets (GridData::
// patch_bricks), or, for grids over 2^24 values and extrapolating ones, by the cells'
// range widened by Catmull-Rom's overshoot (at most 0.477 of it). `nan` is set when the
// grid holds NaN.
Interval grid_value_bounds(const GridData& grid, Interpolation interpolation, int c, Interval x, Interval y, Interval z,
                           bool& nan);

}  // namespace felt
