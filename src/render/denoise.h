// A feature-guided denoiser for volpath's images (render(..., denoise = true)): the
// edge-avoiding a-trous wavelet filter of Dammertz et al. (2010) with the variance
// guidance of SVGF (Schied et al. 2017). Five passes of a 5x5 B3-spline kernel whose
// taps spread 1, 2, 4, 8 and 16 pixels apart; a neighbour's weight falls with its
// difference from the pixel in
//   - luminance, measured in the pixels' standard errors (the variance layer, itself
//     filtered pass by pass), so noise is smoothed and real detail is not;
//   - albedo and alpha (the medium's colour and coverage: edges of a cloud, of a dye);
//   - depth of first scattering, relative to the depth (one cloud before another).
// Pixels with no variance are left as they are, so a noiseless image passes unchanged.
// Deterministic: each pass reads the last and writes its own pixels, in parallel rows.
#pragma once

#include "render/image.h"

namespace felt {

struct DenoiseSettings {
  int passes = 5;
  float sigma_luminance = 4;  // standard errors
  float sigma_albedo = 0.1f;
  float sigma_alpha = 0.1f;
  float sigma_depth = 0.1f;  // relative
};

// Filters img's RGBA in place, guided by its "albedo", "depth" and "variance" layers
// (felt::Error if one is missing: the march's images have none), and keeps the noisy
// RGBA as a layer "noisy" beside them.
void denoise(Image& img, const DenoiseSettings& settings = {});

}  // namespace felt
