// How a cache is read between its cell centres.
#pragma once

namespace felt {

enum class Interpolation : unsigned char {
  Linear,  // trilinear between cell centres
  Cubic,   // Catmull-Rom: interpolating, C1
};

}  // namespace felt
