// fftdivfree (ch. 6.1): the divergence-free part of a velocity, by FFT projection.
#pragma once

#include "field/field.h"
#include "grid/grid_data.h"
#include "math/domain.h"

namespace felt {

enum class FlowBoundary {
  // The flow repeats across space with the region as its period (the notes' fftdivfree).
  Periodic,
  // The region's faces are walls: the velocity normal to each face vanishes on it
  // (sine series along the normal, cosine series along the face; pressure with a
  // zero normal derivative). Smoke in a box.
  Closed,
};

// Samples the vectorfield `u` at the cell centres of `region` and returns the samples
// of its divergence-free part, u - grad p with div u = lap p, as a 3-component grid on
// `region` (world-space vectors; outside the region it reads 0, or repeats if periodic).
//
// The projection is spectral and exact on the series it uses: the result's divergence,
// computed from the same Fourier (periodic) or sine/cosine (closed) series, is zero to
// round-off; a sampled gradient projects to zero and a sampled curl to itself (when
// the series represent them: periodic fields, or gradients of a pressure with zero
// normal derivative at closed walls). Two choices make it a true projection (P P = P):
// - each axis's highest wave (Nyquist; a checkerboard whose derivative the samples
//   cannot see) is removed from the velocity component along that axis, and does not
//   count in the divergence of the others;
// - periodic: the mean velocity (k = 0) is divergence-free and is kept unchanged.
// Rotated regions project in their own axes, which is the same projection.
//
// FFTW single precision: each 3D transform runs as 2D transforms of the xy planes and
// 1D transforms of the z columns, every one single-threaded with FFTW_ESTIMATE plans
// that are made once per shape and reused, and the planes and columns run on all cores;
// so results are bit-identical for any thread count and on every run (measured plans,
// FFTW_MEASURE, may differ from run to run). Throws felt::Error if the velocity is not
// finite somewhere or the work would pass the memory limit.
GridRef fft_divergence_free(const Field& u, const Domain& region, FlowBoundary boundary);

}  // namespace felt
