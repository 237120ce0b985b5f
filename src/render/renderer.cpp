// render(): checks the settings, compiles the fields, classifies empty space, bakes the
// shadow grids, and marches the tiles in parallel.
#include "render/renderer.h"

#include "util/memory_limit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <string>

#include "render/denoise.h"
#include "render/empty_space.h"
#include "render/integrator.h"
#include "render/lights.h"
#include "render/step_sampling.h"
#include "render/volpath.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/progress.h"

namespace felt {

namespace {

using Clock = std::chrono::steady_clock;

void check_settings(const RenderSettings& s, const RenderInputs& in) {
  if (!in.density.valid() || in.density.type() != FieldType::Scalar)
    throw Error("render: density must be a scalarfield");
  if (!in.emission.valid() || in.emission.type() != FieldType::Vector)
    throw Error("render: emission must be a colorfield");
  if (!in.scattering.valid() || in.scattering.type() != FieldType::Vector)
    throw Error("render: scattering must be a colorfield");
  if (!(s.kappa >= 0) || !std::isfinite(s.kappa)) throw Error("render: kappa must be finite and non-negative");
  if (!(s.step > 0) || !std::isfinite(s.step)) throw Error("render: step must be positive");
  if (s.shadow_step && !(*s.shadow_step > 0 && std::isfinite(*s.shadow_step)))
    throw Error("render: shadow step must be positive");
  if (s.samples < 1 || s.samples > 256) throw Error("render: samples must be between 1 and 256");
  if (s.shadow_resolution < 2 || s.shadow_resolution > 2048)
    throw Error("render: shadow resolution must be between 2 and 2048");
  if (!(s.threshold >= 0 && s.threshold < 1)) throw Error("render: threshold must be in [0, 1)");
  if (!std::isfinite(s.exposure) || std::fabs(s.exposure) > 64) throw Error("render: exposure must be within 64 stops");
  if (s.denoise && s.integrator != Integrator::VolPath)
    throw Error("render: denoise needs integrator = \"volpath\" (the march's images are not noisy)");
  if (s.integrator == Integrator::VolPath) {
    if (!(s.kappa > 0)) throw Error("render: integrator \"volpath\" needs kappa > 0 (it samples collisions)");
    if (s.spp < 1 || s.spp > 1 << 20) throw Error("render: spp must be between 1 and 2^20");
    if (s.max_depth < 1 || s.max_depth > 100000) throw Error("render: maxdepth must be between 1 and 100000");
    if (!(s.noise >= 0 && s.noise < 1)) throw Error("render: noise must be in [0, 1) (0: no adaptive sampling)");
    if (s.min_spp < 1) throw Error("render: minspp must be at least 1");
    if (s.majorant_resolution < 0 || s.majorant_resolution > 512)
      throw Error("render: majorantres must be between 0 (automatic) and 512");
  }
  // A march longer than 10^7 steps per ray is a mistake, not a render.
  const Vec3 l = s.bounds.lengths();
  if (double(length(l)) / double(s.step) > 1e7)
    throw Error("render: step is absurdly small for the bounds (more than 10^7 steps per ray)");
  if (s.shadow_step && double(length(l)) / double(*s.shadow_step) > 1e7)
    throw Error("render: shadow step is absurdly small for the bounds (more than 10^7 steps per light ray)");
}

// About how many points the render evaluates the density at (at most: rays that turn
// opaque stop sooner): every pixel's march and every shadow cell's march through the
// occupied share of the bounds. For the backend's choice (field/evaluator.h).
double expected_density_points(const Camera& camera, const std::vector<Light>& lights, const RenderSettings& s,
                               int rows, const EmptySpace* empty) {
  const double occupied = empty ? 1.0 - empty->empty_fraction() : 1.0;
  const double through = double(length(s.bounds.lengths()));
  const double per_step = double(StepSampler(s.sampling, s.samples, s.seed).points_per_step());
  double points = double(camera.width()) * rows * per_step * through / double(s.step);
  if (s.shadows == Shadows::Grid) {
    const double cells = std::pow(double(s.shadow_resolution), 3);
    points += cells * double(lights.size()) * through / double(s.shadow_step.value_or(s.step));
  }
  return points * occupied;
}

Image blank_image(const Camera& camera) {
  Image img;
  img.width = camera.width();
  img.height = camera.height();
  img.rgba.assign(size_t(img.width) * size_t(img.height) * 4, 0.0f);
  return img;
}

// The exposure applied (to the light, and to its variance), then a strip keeps its rows only.
void keep_strip(Image& img, const RenderSettings& s, int row_begin, int row_end) {
  if (s.exposure != 0) {
    const float scale = std::exp2(s.exposure);
    for (size_t i = 0; i < img.rgba.size(); ++i)
      if (i % 4 != 3) img.rgba[i] *= scale;
    for (ImageLayer& l : img.layers)
      if (l.name == "variance")
        for (float& v : l.values) v *= scale * scale;
  }
  if (s.strips <= 1) return;
  auto keep_rows = [&](std::vector<float>& v, size_t channels) {
    v.erase(v.begin() + ptrdiff_t(row_end) * img.width * ptrdiff_t(channels), v.end());
    v.erase(v.begin(), v.begin() + ptrdiff_t(row_begin) * img.width * ptrdiff_t(channels));
  };
  keep_rows(img.rgba, 4);
  for (ImageLayer& l : img.layers) keep_rows(l.values, l.channels.size());
  img.full_height = img.height;
  img.y0 = row_begin;
  img.height = row_end - row_begin;
}

// The tiles of the strip's rows, in parallel, each by `integrator` with its thread's
// worker; then the strip's rows kept.
// `note`, if given, adds to the progress line.
template <class Integrator, class Worker>
Image shade_tiles(Image img, const Integrator& integrator, PerThread<Worker>& workers, const RenderSettings& s,
                  int row_begin, int row_end, std::function<std::string()> note = {}) {
  constexpr int kTile = kTilePixels;
  const int tiles_x = (img.width + kTile - 1) / kTile, first_tile_row = row_begin / kTile;
  const int tiles = tiles_x * ((row_end - row_begin + kTile - 1) / kTile);
  Progress progress("render", tiles, s.progress);
  progress.set_note(std::move(note));
  for_each_batch(
      tiles, 1, workers,
      [&](Worker& w, int64_t t, int64_t) {
        integrator.shade_tile(w, int(t % tiles_x), first_tile_row + int(t / tiles_x), img);
      },
      &progress);
  keep_strip(img, s, row_begin, row_end);
  return img;
}

Image render_volpath(const Camera& camera, const Tapes& tapes, const std::vector<Light>& lights,
                     const RenderSettings& s, int row_begin, int row_end, RenderStats* stats) {
  const auto start = Clock::now();
  // The zones' bounds are the majorants (of about eight march steps, as the march's,
  // unless a resolution is asked for).
  const Vec3 L = s.bounds.lengths();
  const int res = s.majorant_resolution;
  if (res > 0)
    check_allocation(double(res) * res * res * (sizeof(Bound) + sizeof(float) * 2 + 8),
                     "majorants of " + std::to_string(res) + " zones a side");
  const EmptySpace zones = res > 0 ? EmptySpace(tapes.density, s.bounds, std::max({L.x, L.y, L.z}) / float(res), res)
                                   : EmptySpace(tapes.density, s.bounds, 8 * s.step);
  const Majorants majorants(zones, s.bounds, s.kappa);
  PerThread<VolPathWorker> workers([&] { return VolPathWorker(tapes, &zones); });
  const VolPathIntegrator integrator(camera, lights, s, majorants);
  Image img = blank_image(camera);
  VolPathIntegrator::add_layers(img);
  img = shade_tiles(std::move(img), integrator, workers, s, row_begin, row_end,
                    [&] { return integrator.progress_note(); });
  // A strip's pixels must have the whole render's bits: the filter, which reads across
  // the strips' seams, runs after felt assemble joins them.
  if (s.denoise && s.strips > 1) img.denoise_after_assembly = true;
  else if (s.denoise) denoise(img);
  if (stats) {
    stats->empty_fraction = zones.empty_fraction();
    stats->seconds = std::chrono::duration<double>(Clock::now() - start).count();
    double efficiency = 0;
    for (const VolPathWorker& w : workers) {
      stats->field_seconds += w.density.seconds + w.colors.seconds;
      stats->samples += w.density.samples;
      stats->constant_samples += w.density.constant_samples;
      stats->pruned_samples += w.density.pruned_samples;
      stats->tentative_collisions += w.tentative;
      stats->majorant_violations += w.violations;
      efficiency += w.efficiency_sum;
    }
    stats->mean_spp = integrator.mean_spp();
    stats->noise = integrator.mean_noise();
    stats->tracking_efficiency = efficiency / double(std::max<uint64_t>(stats->tentative_collisions, 1));
  }
  return img;
}

}  // namespace

Image render(const Camera& camera, const RenderInputs& in, const std::vector<Light>& lights, const RenderSettings& s,
             RenderStats* stats) {
  check_settings(s, in);
  constexpr int kTile = PacketIntegrator::kTile;
  // A strip marches the same tiles as the whole image does (so each pixel has the same
  // bits), only those of its rows.
  const auto [row_begin, row_end] = strip_rows(camera.height(), s.strip, s.strips, kTile);
  // The float image, and the 8-bit copy a PNG is written from.
  // volpath's layers add ten floats a pixel, and the denoiser's working copies ten more.
  const double floats = s.integrator == Integrator::VolPath ? (s.denoise ? 24 : 14) : 4;
  check_allocation(double(camera.width()) * double(camera.height()) * (floats * sizeof(float) + 4),
                   "a " + std::to_string(camera.width()) + "x" + std::to_string(camera.height()) + " image");
  const auto start = Clock::now();
  Tapes tapes{compile({in.density}), compile({in.emission, in.scattering})};
  if (s.integrator == Integrator::VolPath) return render_volpath(camera, tapes, lights, s, row_begin, row_end, stats);
  // Zones of about eight march steps: fine enough to hug a cloud, coarse enough that a
  // ray crosses few of them.
  std::optional<EmptySpace> empty;
  if (s.skip_empty) empty.emplace(tapes.density, s.bounds, 8 * s.step);
  const EmptySpace* skip = empty ? &*empty : nullptr;

  // T_L grids per light (the production path of ch. 1.1).
  const double points = expected_density_points(camera, lights, s, row_end - row_begin, skip);
  PerThread<MarchWorker> workers([&] { return MarchWorker(tapes, skip, points); });
  std::vector<GridRef> shadow_grids;
  if (s.shadows == Shadows::Grid && !lights.empty()) shadow_grids = bake_shadow_grids(lights, s, skip, workers);

  const PacketIntegrator integrator(camera, lights, s, tapes, shadow_grids, skip);
  Image img = shade_tiles(blank_image(camera), integrator, workers, s, row_begin, row_end);
  if (stats) {
    stats->empty_fraction = empty ? empty->empty_fraction() : 0.0;
    stats->seconds = std::chrono::duration<double>(Clock::now() - start).count();
    for (const MarchWorker& w : workers) {
      stats->field_seconds += w.density.seconds + w.colors.seconds;
      stats->samples += w.density.samples;
      stats->constant_samples += w.density.constant_samples;
      stats->pruned_samples += w.density.pruned_samples;
      stats->compiled_density |= w.density.compiled();
    }
  }
  return img;
}

}  // namespace felt
