// Worley (cellular) noise: distance to the nearest of one random feature point per unit
// cell, with exact derivatives.
#pragma once

#include <cstdint>

namespace felt {

// Writes 1, 4 or 10 values (leaf_output_count(1, order)) for order 0, 1, 2. The search is
// exact: every cell that could hold a nearer point than the best found is visited.
void worley_noise(uint32_t seed, float x, float y, float z, int order, float* out);

}  // namespace felt
