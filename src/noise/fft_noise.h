// FFT noise (fig. 3.4): a periodic Gaussian random field with a Gaussian spectrum.
#pragma once

#include <cstdint>

#include "grid/grid_data.h"

namespace felt {

// White noise on the cells of `domain`, filtered in Fourier space by the Gaussian
// spectrum exp(-|k|^2 l^2 / 2) (l = `correlation_length`, in world units), then scaled
// to zero mean and unit variance. The grid is periodic: it repeats across all of space with the
// domain as its cell, so layers may sample it at any frequency. It is a pure function of
// (domain, correlation_length, seed).
GridRef fft_noise(const Domain& domain, float correlation_length, uint32_t seed);

}  // namespace felt
