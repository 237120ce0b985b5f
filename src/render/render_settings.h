// What a render is asked to do: lights, sampling, shadows, the settings, the fields,
// and the statistics it reports.
#pragma once

#include <cstdint>
#include <optional>

#include "field/field.h"
#include "math/domain.h"
#include "render/environment.h"
#include "render/phase.h"

namespace felt {

struct Light {
  enum class Kind { Point, Directional } kind = Kind::Directional;
  Vec3 position;   // point lights
  Vec3 direction;  // directional lights: the direction the light travels (unit)
  Vec3 color{1, 1, 1};
};

// How Delta T of a march step is computed (appendix A.0.2).
enum class Sampling {
  Constant,   // density at the start of the step (A.26)
  Linear,     // average of the densities at both ends (A.27)
  Jittered,   // average of `samples` densities at random points of the step (A.29)
  Subdivide,  // `samples` sub-steps split at ordered random points (end of A.0.2)
};

enum class Shadows {
  Exact,  // march toward each light from every lit sample
  Grid,   // precompute T_L per light on a grid over `shadow_domain` (the production path)
};

// Which estimator render() runs.
enum class Integrator {
  March,    // the notes' single-scattering march (A.22), the default
  VolPath,  // unbiased multiple scattering by delta and ratio tracking (render/volpath.h)
};

struct RenderSettings {
  Integrator integrator = Integrator::March;
  float kappa = 1;     // extinction coefficient
  float step = 0.01f;  // march step Delta s
  Sampling sampling = Sampling::Constant;
  int samples = 4;  // for Jittered and Subdivide
  Shadows shadows = Shadows::Exact;
  std::optional<float> shadow_step;     // default: the march step
  int shadow_resolution = 64;           // cells along the longest side of the shadow grid
  std::optional<Domain> shadow_domain;  // default: the bounds
  Phase phase = Phase::isotropic();
  float threshold = 1e-3f;  // stop a ray when T falls below this
  Domain bounds;            // the march runs where rays cross this box
  bool progress = false;    // a progress bar on stderr
  // Skip steps where the interval evaluator proves the density <= 0; the image is
  // the same bits either way.
  bool skip_empty = true;
  uint32_t seed = 0;  // jitter
  // Render only strip `strip` of `strips`: horizontal strips of whole tile rows (16
  // pixels), the pieces of a farm render; each pixel has the bits of the whole render.
  int strip = 0, strips = 1;
  // Both integrators: the image's light times 2^exposure (alpha untouched), as a
  // camera's exposure in stops; 0 leaves every bit as rendered.
  float exposure = 0;
  // volpath: paths per pixel, scatterings per path at most, the light from afar that
  // surrounds the volume, and whether camera rays show it through the volume (then the
  // image is opaque; else it holds the volume alone, premultiplied, as the march's).
  int spp = 16;
  // Adaptive sampling (noise > 0): a pixel stops, after min_spp paths and at every 8th
  // after, once the standard error of its luminance is within `noise` of it (and that
  // of its alpha within `noise`); spp is then the most any pixel takes.
  float noise = 0;
  int min_spp = 16;
  // Zones of the majorants along the bounds' longest side (0: automatic, about eight
  // march steps, at most 64 a side). Finer zones bound a thin shell more tightly (fewer
  // tentative collisions) but cost classification and steps of the trackers' walks.
  int majorant_resolution = 0;
  int max_depth = 64;
  Environment sky;
  bool sky_visible = false;
  // The feature-guided denoiser over the whole image (render/denoise.h); the noisy
  // RGBA is kept as a layer "noisy". A strip is left noisy for felt assemble to denoise.
  bool denoise = false;
};

struct RenderInputs {
  Field density;                            // scalar, >= 0
  Field emission = Field(Vec3(0, 0, 0));    // C_E, RGB
  Field scattering = Field(Vec3(1, 1, 1));  // C_S, RGB
};

struct RenderStats {
  double seconds = 0;
  double field_seconds = 0;       // summed over threads: time inside the field evaluator
  uint64_t samples = 0;           // density samples (primary and shadow)
  uint64_t constant_samples = 0;  // of them, those a constant zone answered unevaluated
  uint64_t pruned_samples = 0;    // and those a zone's pruned tape evaluated
  double empty_fraction = 0;      // share of the bounds' zones proven empty (and skipped)
  bool compiled_density = false;  // the density's full tape ran on the compiled backend
  // volpath: tentative collisions of its trackers, those where the extinction exceeded
  // the majorant (0 by construction: a debug count), and the mean extinction / majorant
  // over them (the tracking efficiency).
  uint64_t tentative_collisions = 0, majorant_violations = 0;
  double tracking_efficiency = 0;
  // volpath: the mean paths a pixel, and the mean relative standard error of the pixels.
  double mean_spp = 0, noise = 0;
};

}  // namespace felt
