// Delta tracking, ratio tracking and next-event estimation, a tile's paths at a time.
#include "render/volpath.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "math/hash_rng.h"
#include "render/lights.h"
#include "render/luminance.h"

namespace felt {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;

float max_component(const Vec3& v) { return std::max({v.x, v.y, v.z}); }

// The power heuristic's weight of a draw of density a against another technique's b
// (either may be infinite: a phase function's forward peak).
float power_heuristic(float a, float b) {
  if (!(b < INFINITY)) return 0;
  if (!(a < INFINITY)) return 1;
  const double a2 = double(a) * double(a), b2 = double(b) * double(b);
  return a2 > 0 ? float(a2 / (a2 + b2)) : 0.0f;
}

// Any unit vector perpendicular to the unit d, and a third completing the frame.
void frame_of(const Vec3& d, Vec3& e1, Vec3& e2) {
  e1 = std::fabs(d.x) < 0.9f ? normalize(cross(d, Vec3(1, 0, 0))) : normalize(cross(d, Vec3(0, 1, 0)));
  e2 = cross(d, e1);
}

// The variance of the mean of n samples of sum `sum` and sum of squares `sum2`.
double variance_of_mean(double sum, double sum2, uint32_t n) {
  if (n < 2) return 0;
  const double mean = sum / double(n);
  return std::max(0.0, (sum2 - double(n) * mean * mean) / (double(n) - 1)) / double(n);
}

// A pixel's standard error relative to its luminance (floored at 1e-4: dark pixels are
// judged absolutely), or, if larger, its alpha's standard error.
double relative_error(const VolPathWorker::PixelSums& p) {
  const double lum = std::sqrt(variance_of_mean(p.lum, p.lum2, p.samples)) /
                     std::max(p.lum / double(std::max<uint32_t>(p.samples, 1)), 1e-4);
  return std::max(lum, std::sqrt(variance_of_mean(p.T, p.T2, p.samples)));
}

bool within_noise(const VolPathWorker::PixelSums& p, float noise) { return relative_error(p) <= double(noise); }

}  // namespace

VolPathIntegrator::VolPathIntegrator(const Camera& camera, const std::vector<Light>& lights,
                                     const RenderSettings& settings, const Majorants& majorants)
    : cam_(camera), lights_(lights), s_(settings), majorants_(majorants), phase_(settings.phase) {}

void VolPathIntegrator::add_layers(Image& img) {
  img.add_layer("albedo", {"R", "G", "B"});
  img.add_layer("depth", {"Z"});
  img.add_layer("transmittance", {"Y"});
  img.add_layer("variance", {"R", "G", "B", "A"});
  img.add_layer("samples", {"Y"});
}

void VolPathIntegrator::Running::add(double spp, double noise, uint64_t pixels) {
  const std::lock_guard<std::mutex> lock(m_);
  spp_ += spp, noise_ += noise, pixels_ += pixels;
}

double VolPathIntegrator::Running::mean_spp() const {
  const std::lock_guard<std::mutex> lock(m_);
  return spp_ / double(std::max<uint64_t>(pixels_, 1));
}

double VolPathIntegrator::Running::mean_noise() const {
  const std::lock_guard<std::mutex> lock(m_);
  return noise_ / double(std::max<uint64_t>(pixels_, 1));
}

std::string VolPathIntegrator::Running::note() const {
  if (mean_spp() == 0) return {};
  char line[96];
  std::snprintf(line, sizeof line, "%.1f paths/pixel, noise %.2f%%", mean_spp(), 100 * mean_noise());
  return line;
}

float VolPathIntegrator::random(Track& t) const { return unit_float(hash32(t.key, t.dim++)); }

bool VolPathIntegrator::start(Track& t, const Vec3& o, const Vec3& d, float t1) const {
  t.o = o;
  t.d = d;
  if (!t.walk.begin(majorants_, o, d, 0.0f, t1)) return false;
  t.t = t.walk.start();
  t.end = t.t;
  t.mu = 0;
  t.exact = -1;
  t.tau = -1;
  return true;
}

bool VolPathIntegrator::next_tentative(Track& t, float* transmittance) const {
  // A flight is an exponential optical depth of the majorant, drawn once and spent run
  // by run: the distance redrawing at each run's start would give (the exponential is
  // memoryless), with one logarithm a flight instead of one a run crossed.
  for (;;) {
    if (transmittance && t.exact >= 0) {
      *transmittance *= std::exp(-t.exact * (t.end - t.t));
    } else if (t.mu > 0) {
      if (t.tau < 0) t.tau = -std::log(1.0f - random(t));
      const float at = t.t + t.tau / t.mu;
      if (at < t.end) {
        t.t = at;
        t.tau = -1;
        return true;
      }
      t.tau = std::max(0.0f, t.tau - t.mu * (t.end - t.t));
    }
    t.t = t.end;
    if (!t.walk.next(&t.end, &t.mu, &t.exact)) return false;
  }
}

void VolPathIntegrator::queue(VolPathWorker& w, const Track& t, size_t owner) {
  const Vec3 p = t.o + t.d * t.t;
  w.x.push_back(p.x), w.y.push_back(p.y), w.z.push_back(p.z);
  w.owner.push_back(uint32_t(owner));
}

float VolPathIntegrator::ratio_at(VolPathWorker& w, size_t k, const Track& t) {
  const float ratio = w.rho[k] / t.mu;
  ++w.tentative;
  w.efficiency_sum += double(ratio);
  if (ratio > 1) ++w.violations;  // never, by construction (render/majorants.h)
  return ratio;
}

void VolPathIntegrator::extinction(VolPathWorker& w, size_t n) const {
  w.rho.resize(n);
  float* o = w.rho.data();
  // Every point is looked up in the zones: constant ones give their value, others
  // their pruned tape (the same bits as the full tape).
  w.everywhere.resize(n, 1);
  w.density.eval(w.x.data(), w.y.data(), w.z.data(), n, &o, w.everywhere.data());
  for (size_t i = 0; i < n; ++i) w.rho[i] = s_.kappa * std::max(0.0f, w.rho[i]);  // NaN reads as 0, as in the march
}

float VolPathIntegrator::phase(float cos_theta) const { return float(phase_.value(double(cos_theta))); }

Vec3 VolPathIntegrator::sample_phase(Track& t, const Vec3& d, float* weight) const {
  const float u1 = random(t), u2 = random(t);
  double w;
  const float c = float(phase_.sample(double(u1), &w));
  *weight = float(w);
  const float sn = std::sqrt(std::max(0.0f, 1 - c * c)), phi = 2 * kPi * u2;
  Vec3 e1, e2;
  frame_of(d, e1, e2);
  return normalize(e1 * (sn * std::cos(phi)) + e2 * (sn * std::sin(phi)) + d * c);
}

Vec3 VolPathIntegrator::sky_seen(const Vec3& d, float phase_pdf) const {
  const Vec3 L = s_.sky.radiance(d);
  if (s_.sky.uniform()) return L;
  return L * power_heuristic(phase_pdf, s_.sky.pdf(d));
}

void VolPathIntegrator::aim_at_sky(VolPathWorker& w, VolPathWorker::Path& path, size_t owner, const Vec3& p,
                                   const Vec3& through) const {
  const float u1 = random(path.track), u2 = random(path.track);
  const Environment::Sample e = s_.sky.sample(u1, u2);
  if (!(e.pdf > 0)) return;
  const float cos_theta = dot(e.direction, path.track.d);
  const float weight = phase(cos_theta) / e.pdf * power_heuristic(e.pdf, float(phase_.pdf(double(cos_theta))));
  VolPathWorker::Shadow sh;
  sh.weight = hadamard(through, e.radiance) * weight;
  if (!(max_component(sh.weight) > 0)) return;
  sh.path = owner;
  sh.track.key = hash32(path.track.key, path.track.dim, 0xfffffffeu);
  if (!start(sh.track, p, e.direction, INFINITY)) {
    path.L += sh.weight;  // nothing between the point and the sky
    return;
  }
  w.shadows.push_back(sh);
}

void VolPathIntegrator::track_shadows(VolPathWorker& w) const {
  for (;;) {
    w.x.clear(), w.y.clear(), w.z.clear(), w.owner.clear();
    for (size_t i = 0; i < w.shadows.size(); ++i) {
      VolPathWorker::Shadow& sh = w.shadows[i];
      if (!sh.alive) continue;
      if (!next_tentative(sh.track, &sh.T)) {  // out of the medium: what is left arrives
        sh.alive = false;
        if (sh.camera) {
          w.sample_T[sh.path] = sh.T;
          if (s_.sky_visible) w.sample_rgb[sh.path] += s_.sky.radiance(sh.track.d) * sh.T;
        } else w.paths[sh.path].L += sh.weight * sh.T;
        continue;
      }
      queue(w, sh.track, i);
    }
    const size_t n = w.owner.size();
    if (n == 0) break;
    extinction(w, n);
    for (size_t k = 0; k < n; ++k) {
      VolPathWorker::Shadow& sh = w.shadows[w.owner[k]];
      sh.T *= std::max(0.0f, 1 - ratio_at(w, k, sh.track));
      // Russian roulette on a faint transmittance: unbiased, and it ends long rays.
      if (sh.T <= 0) {
        sh.alive = false;
      } else if (sh.T < 0.1f) {
        if (random(sh.track) < 0.5f) {
          sh.alive = false;  // absorbed: adds nothing
        } else {
          sh.T *= 2;
        }
      }
    }
  }
  w.shadows.clear();
}

void VolPathIntegrator::shade_tile(VolPathWorker& w, int tx, int ty, Image& img) const {
  const int x0 = tx * kTile, y0 = ty * kTile;
  const int x1 = std::min(x0 + kTile, img.width), y1 = std::min(y0 + kTile, img.height);
  const int tw = x1 - x0;
  const size_t pixels = size_t(tw) * size_t(y1 - y0);
  w.sums.assign(pixels, VolPathWorker::PixelSums());
  w.sample_rgb.assign(pixels, Vec3(0, 0, 0));
  w.sample_T.assign(pixels, 0.0f);
  const int min_spp = std::min(s_.min_spp, s_.spp);
  for (int sample = 0; sample < s_.spp; ++sample) {
    // Adaptive sampling: every 8 samples from min_spp on, pixels within the noise
    // threshold stop (each pixel's samples are its own: the same bits on any thread count).
    if (s_.noise > 0 && sample >= min_spp && (sample - min_spp) % 8 == 0) {
      bool any_left = false;
      for (VolPathWorker::PixelSums& p : w.sums) {
        p.converged = p.converged || within_noise(p, s_.noise);
        any_left |= !p.converged;
      }
      if (!any_left) break;
    }
    w.paths.clear();
    w.shadows.clear();
    // Camera paths, jittered within their pixels, and the camera rays' transmittance.
    for (size_t q = 0; q < pixels; ++q) {
      if (w.sums[q].converged) continue;
      const int px = x0 + int(q % size_t(tw)), py = y0 + int(q / size_t(tw));
      VolPathWorker::Path path;
      path.pixel = q;
      path.track.key = hash32(s_.seed, uint32_t(py * 65536 + px), uint32_t(sample));
      const float jx = random(path.track), jy = random(path.track);
      const Ray ray = cam_.ray(float(px) + jx, float(py) + jy);
      if (!start(path.track, ray.origin, ray.direction, INFINITY)) {
        w.sample_T[q] = 1;  // no medium on this ray
        if (s_.sky_visible) w.sample_rgb[q] += s_.sky.radiance(ray.direction);
        continue;
      }
      VolPathWorker::Shadow camera;
      camera.track = path.track;
      camera.track.key = hash32(path.track.key, 0xffffffffu);
      camera.track.dim = 0;
      camera.path = q;
      camera.camera = true;
      w.shadows.push_back(camera);
      w.paths.push_back(path);
    }
    track_shadows(w);
    bool any = !w.paths.empty();
    while (any) {
      // Every live path to its next tentative collision.
      w.x.clear(), w.y.clear(), w.z.clear(), w.owner.clear();
      for (size_t i = 0; i < w.paths.size(); ++i) {
        VolPathWorker::Path& path = w.paths[i];
        if (!path.alive) continue;
        if (!next_tentative(path.track)) {  // left the medium: the sky, seen after a scattering
          path.alive = false;
          if (path.depth > 0) path.L += hadamard(path.beta, sky_seen(path.track.d, path.phase_pdf));
          continue;
        }
        queue(w, path.track, i);
      }
      const size_t n = w.owner.size();
      if (n == 0) break;
      extinction(w, n);
      // Real collisions with probability extinction / majorant; the rest are null.
      w.hits.clear();
      for (size_t k = 0; k < n; ++k) {
        VolPathWorker::Path& path = w.paths[w.owner[k]];
        if (random(path.track) < ratio_at(w, k, path.track)) w.hits.push_back(uint32_t(k));
      }
      // Emission and albedo where they collided, in one batch (the points compacted).
      const size_t m = w.hits.size();
      for (size_t h = 0; h < m; ++h) {
        const size_t k = w.hits[h];
        w.x[h] = w.x[k], w.y[h] = w.y[k], w.z[h] = w.z[k];
      }
      float* co[6];
      for (int c = 0; c < 6; ++c) {
        w.c[c].resize(m);
        co[c] = w.c[c].data();
      }
      w.colors.eval(w.x.data(), w.y.data(), w.z.data(), m, co);
      for (size_t h = 0; h < m; ++h) {
        VolPathWorker::Path& path = w.paths[w.owner[w.hits[h]]];
        const Vec3 p(w.x[h], w.y[h], w.z[h]);
        const Vec3 emission(w.c[0][h], w.c[1][h], w.c[2][h]);
        const Vec3 albedo(std::clamp(w.c[3][h], 0.0f, 1.0f), std::clamp(w.c[4][h], 0.0f, 1.0f),
                          std::clamp(w.c[5][h], 0.0f, 1.0f));
        // Emission per unit length emission * density over extinction kappa * density:
        // the collision estimator's weight.
        path.L += hadamard(path.beta, emission) * (1 / s_.kappa);
        if (path.depth == 0) {  // the first scattering: the albedo and depth AOVs
          VolPathWorker::PixelSums& sums = w.sums[path.pixel];
          for (int c = 0; c < 3; ++c) sums.albedo[c] += double(albedo[c]);
          sums.depth += double(length(p - path.track.o));
          ++sums.collided;
        }
        if (path.depth + 1 > s_.max_depth) {
          path.alive = false;
          continue;
        }
        const Vec3 through = hadamard(path.beta, albedo);
        // Next-event estimation toward each light (irradiance 4 pi its colour).
        for (size_t li = 0; li < lights_.size(); ++li) {
          const Light& l = lights_[li];
          const Vec3 to = toward_light(l, p);
          const float reach = l.kind == Light::Kind::Point ? length(l.position - p) : INFINITY;
          VolPathWorker::Shadow sh;
          sh.weight = hadamard(through, l.color) * (4 * kPi * phase(dot(to, path.track.d)));
          sh.path = w.owner[w.hits[h]];
          sh.track.key = hash32(path.track.key, path.track.dim, uint32_t(li));
          if (max_component(sh.weight) <= 0) continue;
          if (!start(sh.track, p, to, reach)) {
            path.L += sh.weight;  // nothing between the point and the light
            continue;
          }
          w.shadows.push_back(sh);
        }
        if (!s_.sky.uniform()) aim_at_sky(w, path, w.owner[w.hits[h]], p, through);
        // Scatter: the albedo's share continues, in a direction drawn from the phase.
        ++path.depth;
        path.beta = through;
        if (path.depth >= 3) {
          const float survive = std::min(1.0f, std::max(max_component(path.beta), 0.05f));
          if (random(path.track) >= survive) {
            path.alive = false;
            continue;
          }
          path.beta = path.beta * (1 / survive);
        }
        if (!(max_component(path.beta) > 0)) {
          path.alive = false;
          continue;
        }
        float weight;
        const Vec3 d = sample_phase(path.track, path.track.d, &weight);
        path.beta = path.beta * weight;
        if (!s_.sky.uniform()) path.phase_pdf = float(phase_.pdf(double(dot(d, path.track.d))));
        if (!start(path.track, p, d, INFINITY)) {
          path.alive = false;  // no medium ahead: it sees the sky at once
          path.L += hadamard(path.beta, sky_seen(d, path.phase_pdf));
        }
      }
      track_shadows(w);
      any = false;
      for (const VolPathWorker::Path& path : w.paths) any |= path.alive;
    }
    for (const VolPathWorker::Path& path : w.paths) w.sample_rgb[path.pixel] += path.L;
    // This sample into each pixel's sums.
    for (size_t q = 0; q < pixels; ++q) {
      VolPathWorker::PixelSums& p = w.sums[q];
      if (p.converged) continue;
      const Vec3 L = w.sample_rgb[q];
      const double T = double(w.sample_T[q]), lum = double(luminance(L));
      for (int c = 0; c < 3; ++c) {
        p.rgb[c] += double(L[c]);
        p.rgb2[c] += double(L[c]) * double(L[c]);
      }
      p.lum += lum, p.lum2 += lum * lum;
      p.T += T, p.T2 += T * T;
      ++p.samples;
      w.sample_rgb[q] = Vec3(0, 0, 0);
      w.sample_T[q] = 0;
    }
  }
  write_pixels(w, x0, y0, tw, img);
}

void VolPathIntegrator::write_pixels(const VolPathWorker& w, int x0, int y0, int tw, Image& img) const {
  ImageLayer* albedo = &img.layers[kAlbedo];
  ImageLayer* depth = &img.layers[kDepth];
  ImageLayer* transmittance = &img.layers[kTransmittance];
  ImageLayer* variance = &img.layers[kVariance];
  ImageLayer* samples = &img.layers[kSamples];
  double noise = 0, spp = 0;
  for (size_t q = 0; q < w.sums.size(); ++q) {
    const VolPathWorker::PixelSums& p = w.sums[q];
    const size_t at = size_t(y0 + int(q / size_t(tw))) * size_t(img.width) + size_t(x0 + int(q % size_t(tw)));
    const double n = double(std::max<uint32_t>(p.samples, 1));
    float* px = &img.rgba[4 * at];
    for (int c = 0; c < 3; ++c) {
      px[c] = float(p.rgb[c] / n);
      albedo->at(at)[c] = p.collided ? float(p.albedo[c] / double(p.collided)) : 0.0f;
      variance->at(at)[c] = float(variance_of_mean(p.rgb[c], p.rgb2[c], p.samples));
    }
    px[3] = s_.sky_visible ? 1.0f : float(1 - p.T / n);
    variance->at(at)[3] = s_.sky_visible ? 0.0f : float(variance_of_mean(p.T, p.T2, p.samples));
    depth->at(at)[0] = p.collided ? float(p.depth / double(p.collided)) : 0.0f;
    transmittance->at(at)[0] = float(p.T / n);
    samples->at(at)[0] = float(p.samples);
    noise += relative_error(p);
    spp += double(p.samples);
  }
  done_.add(spp, noise, uint64_t(w.sums.size()));
}

}  // namespace felt
