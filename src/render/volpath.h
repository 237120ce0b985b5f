// The physically based integrator, render(..., integrator = "volpath"): an unbiased
// estimator of the volume rendering equation with multiple scattering (docs/rendering.md,
// "Multiple scattering"). Free flights by delta tracking and transmittances toward the
// lights by ratio tracking, both against the piecewise-constant majorants of
// render/majorants.h (guaranteed by the density's interval bounds); the phase function
// sampled (render/phase.h: isotropic and Henyey-Greenstein exactly, Fournier-Forand from
// a table, weighted); Russian roulette; at most `max_depth` scatterings.
//
// The physical reading of the inputs: extinction kappa * density; single-scattering
// albedo `scattering`, clamped to [0, 1] per channel; emitted radiance per unit length
// `emission` * density (the march's own emission term), scattered like any other light;
// a light of colour c gives irradiance 4 pi c, so that the march's unnormalised
// isotropic P = 1 and this integrator's normalised 1 / (4 pi) light a medium alike;
// `sky` (render/environment.h) lights the volume from every direction: a constant sky
// by phase sampling alone, a gradient or a map also by shadow rays aimed at it, the two
// weighed by the power heuristic. The image holds premultiplied RGBA as the march's
// does: RGB the light the volume sends toward the camera (the sky seen straight through
// it excluded), A = 1 - T of the camera ray (estimated by ratio tracking), so
// compositing over the sky gives the whole picture; with `sky_visible` the sky seen
// through the volume is in RGB and the image is opaque.
//
// Paths are traced a tile at a time as a wavefront: every live path of a tile takes its
// next tentative collision, their densities are evaluated in one batch, and so on; the
// shadow rays a round spawns are tracked together the same way. Random numbers are hashes
// of (seed, pixel, sample, dimension): the same bits on any thread count.
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/density_eval.h"
#include "render/image.h"
#include "render/majorants.h"
#include "render/march_worker.h"
#include "render/render_settings.h"

namespace felt {

// One thread's evaluators and lanes.
struct VolPathWorker {
  DensityEval density;
  TimedEval colors;
  // Tracker state (paths, shadow rays) and the round's points.
  struct Track {
    Vec3 o, d;
    float t = 0;                // where it is
    float end = 0, mu = 0;      // the end and majorant of the run of zones it is in
    float exact = -1;           // the run\'s extinction where it is one constant, else -1
    float tau = -1;             // optical depth left of the flight under way (< 0: none)
    Majorants::Walk walk;       // the runs ahead
    uint32_t key = 0, dim = 0;  // its random numbers: hash32(key, dim++)
  };
  struct Path {
    Track track;
    Vec3 beta{1, 1, 1}, L;
    float phase_pdf = 0;  // the density its last scattering drew its direction with
    int depth = 0;
    size_t pixel = 0;  // in the tile
    bool alive = true;
  };
  struct Shadow {
    Track track;
    Vec3 weight;  // what full transmission adds
    float T = 1;
    size_t path = 0;  // its path, or (camera transmittance) its pixel
    bool camera = false;
    bool alive = true;
  };
  std::vector<Path> paths;
  std::vector<Shadow> shadows;
  std::vector<uint32_t> owner, hits;
  std::vector<uint8_t> everywhere;  // all ones: every point is looked up in the zones
  std::vector<float> x, y, z, rho, c[6];
  // Per pixel of the tile: this sample's light and camera transmittance, and the sums
  // over its samples so far (the pixel's estimate, its variance, its AOVs).
  struct PixelSums {
    double rgb[3] = {}, rgb2[3] = {}, lum = 0, lum2 = 0, T = 0, T2 = 0;
    double albedo[3] = {}, depth = 0;  // at first scatterings (depth: from the camera)
    uint32_t collided = 0, samples = 0;
    bool converged = false;  // adaptive sampling stopped it
  };
  std::vector<Vec3> sample_rgb;
  std::vector<float> sample_T;
  std::vector<PixelSums> sums;
  // Statistics: tentative collisions, those where the extinction exceeded the majorant
  // (never, by construction), and the sum of extinction / majorant over them.
  uint64_t tentative = 0, violations = 0;
  double efficiency_sum = 0;

  VolPathWorker(const Tapes& t, const EmptySpace* zones) : density(t.density, zones), colors(t.colors) {}
};

class VolPathIntegrator {
 public:
  static constexpr int kTile = kTilePixels;

  VolPathIntegrator(const Camera& camera, const std::vector<Light>& lights, const RenderSettings& settings,
                    const Majorants& majorants);

  // The layers (AOVs) shade_tile writes beside RGBA, in this order: the mean albedo at
  // the samples' first scatterings and the mean distance from the camera to them (over
  // the samples that scattered; 0 where none did), the camera
  // ray's mean transmittance, the variance of the pixel's RGBA estimate, and the paths
  // it took.
  enum Layer { kAlbedo, kDepth, kTransmittance, kVariance, kSamples };
  static void add_layers(Image& img);

  // Traces the tile's paths, sample after sample, and writes its pixels.
  void shade_tile(VolPathWorker& w, int tx, int ty, Image& img) const;
  // Over the tiles done so far: the progress line's note, and the mean paths a pixel
  // and relative standard error (the statistics, once every tile is done).
  std::string progress_note() const { return done_.note(); }
  double mean_spp() const { return done_.mean_spp(); }
  double mean_noise() const { return done_.mean_noise(); }

 private:
  using Track = VolPathWorker::Track;
  float random(Track& t) const;
  // A tracker from o along d over [0, t1] inside the bounds; false if it meets no medium.
  bool start(Track& t, const Vec3& o, const Vec3& d, float t1) const;
  // Moves a tracker to its next tentative collision; false when it leaves the medium.
  // A ratio tracker (`transmittance` given) crosses runs of one constant extinction in
  // one step, multiplying *transmittance by their exact exp(-extinction * length).
  bool next_tentative(Track& t, float* transmittance = nullptr) const;
  // A tracker's tentative collision queued for the round's batch (owner: its index).
  static void queue(VolPathWorker& w, const Track& t, size_t owner);
  // The extinction at the round's n queued points.
  void extinction(VolPathWorker& w, size_t n) const;
  // Extinction over majorant at the k-th, counted for the statistics.
  static float ratio_at(VolPathWorker& w, size_t k, const Track& t);
  // Ratio-tracks every live shadow ray to its end, adding what reaches it.
  void track_shadows(VolPathWorker& w) const;
  // Normalised phase function value, and a direction drawn from it around d (with the
  // weight value / density the draw needs: 1 where sampled exactly).
  float phase(float cos_theta) const;
  Vec3 sample_phase(Track& t, const Vec3& d, float* weight) const;
  // The sky's radiance toward d as a path that scattered with phase density
  // `phase_pdf` sees it: weighed against the sky's own draws where those are made.
  Vec3 sky_seen(const Vec3& d, float phase_pdf) const;
  // Next-event estimation toward the sky from a collision at p of a path along d, with
  // `through` its weight after the albedo: a shadow ray queued (or its light added).
  void aim_at_sky(VolPathWorker& w, VolPathWorker::Path& path, size_t owner, const Vec3& p, const Vec3& through) const;

  void write_pixels(const VolPathWorker& w, int x0, int y0, int tw, Image& img) const;

  // The tiles done so far (every thread adds to it).
  class Running {
   public:
    void add(double spp, double noise, uint64_t pixels);
    std::string note() const;
    double mean_spp() const;
    double mean_noise() const;

   private:
    mutable std::mutex m_;
    double spp_ = 0, noise_ = 0;
    uint64_t pixels_ = 0;
  };
  mutable Running done_;
  const Camera& cam_;
  const std::vector<Light>& lights_;
  const RenderSettings& s_;
  const Majorants& majorants_;
  PhaseSampler phase_;
};

}  // namespace felt
