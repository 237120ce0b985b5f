// The packet march of a tile.
#include "render/integrator.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "grid/sampler.h"
#include "render/lights.h"
#include "render/ray_box.h"

namespace felt {

namespace {

// (1 - exp(-x)) / kappa for optical depth x = kappa * rho * ds, accurate as x -> 0.
inline float one_minus_dt_over_kappa(float x, float kappa, float rho_ds) {
  return kappa > 0 ? float(-std::expm1(-double(x)) / double(kappa)) : rho_ds;
}

}  // namespace

PacketIntegrator::PacketIntegrator(const Camera& camera, const std::vector<Light>& lights,
                                   const RenderSettings& settings, const Tapes& tapes,
                                   const std::vector<GridRef>& shadow_grids, const EmptySpace* empty)
    : cam_(camera),
      lights_(lights),
      s_(settings),
      shadow_grids_(shadow_grids),
      empty_(empty),
      sampler_(settings.sampling, settings.samples, settings.seed) {
  // Colours that do not vary are evaluated once here, not at every lit point.
  if (!tapes.colors.reads_position()) {
    std::array<float, 6> c{};
    const auto ev = make_point_evaluator(tapes.colors);
    const float origin = 0;
    float* out[6];
    for (int k = 0; k < 6; ++k) out[k] = &c[size_t(k)];
    ev->eval(&origin, &origin, &origin, 1, out);
    constant_colours_ = c;
  }
}

void PacketIntegrator::shade_tile(MarchWorker& w, int tx, int ty, Image& img) const {
  const int x0 = tx * kTile, y0 = ty * kTile;
  const int x1 = std::min(x0 + kTile, img.width), y1 = std::min(y0 + kTile, img.height);
  std::vector<RayState>& rays = w.rays;
  std::vector<uint32_t>& live = w.live;  // rays still marching, in pixel order
  rays.clear();
  live.clear();
  w.spans.clear();
  for (int py = y0; py < y1; ++py)
    for (int px = x0; px < x1; ++px) {
      RayState r;
      r.ray = cam_.ray(float(px) + 0.5f, float(py) + 0.5f);
      r.px = px;
      r.py = py;
      if (intersect(s_.bounds, r.ray, r.t0, r.t1) && r.t1 > r.t0) {
        if (empty_) {
          r.span = uint32_t(w.spans.size());
          empty_->occupied(r.ray.origin, r.ray.direction, r.t0, r.t1, w.spans);
          r.span_end = uint32_t(w.spans.size());
        }
        live.push_back(uint32_t(rays.size()));
      }
      rays.push_back(r);
    }
  const EmptySpace::Span* spans = empty_ ? w.spans.data() : nullptr;
  const int per_ray = sampler_.points_per_step();
  // Each round takes up to `steps` next steps of every live ray (as the light march
  // does, render/lights.cpp): a zone's pruned tape gets several of a ray's points at
  // once. The steps are accumulated in order and a ray stops at the step where it
  // stopped one step a round, so the image keeps its bits; the density is evaluated at
  // most steps - 1 steps past an opaque point, colour and light never.
  const int steps = std::clamp(32 / per_ray, 1, 16);
  const bool subdivide = s_.sampling == Sampling::Subdivide;
  // Constant and linear steps put their points at the same fractions every time.
  const bool fixed_offsets = s_.sampling == Sampling::Constant || s_.sampling == Sampling::Linear;
  float offsets[StepSampler::kMostPoints], lengths[StepSampler::kMostPoints];
  if (fixed_offsets) sampler_.offsets(0, 0, 0, offsets, lengths);
  const size_t most = rays.size() * size_t(per_ray) * size_t(steps);
  w.x.resize(most);
  w.y.resize(most);
  w.z.resize(most);
  w.rho.resize(most);
  w.owner.resize(most);
  w.candidate.resize(most);
  w.segment.resize(most);
  std::vector<uint32_t>& owner = w.owner;
  while (!live.empty()) {
    // Gather the points of each live ray's next occupied steps (rays that became
    // opaque, or ran out of occupied steps, leave the packet): a ray's points are
    // consecutive, step by step.
    size_t n = 0, still = 0;
    for (const uint32_t r : live) {
      RayState& st = rays[r];
      if (st.T < s_.threshold) continue;
      int taken = 0;
      for (; taken < steps && next_occupied_step(spans, st.span, st.span_end, st.t0, st.t1, s_.step, st.k); ++taken) {
        const int step = st.k++;
        const float start = st.t0 + float(step) * s_.step;
        const float len = std::min(s_.step, st.t1 - start);
        const uint8_t candidate = spans && spans[st.span].special;
        if (per_ray == 1) {  // constant sampling: the step's start (offset 0)
          owner[n] = r;
          w.candidate[n] = candidate;
          w.segment[n] = len;
          const Vec3 p = st.ray.origin + st.ray.direction * start;
          w.x[n] = p.x;
          w.y[n] = p.y;
          w.z[n] = p.z;
          ++n;
          continue;
        }
        if (!fixed_offsets) sampler_.offsets(st.px, st.py, step, offsets, lengths);
        for (int j = 0; j < per_ray; ++j, ++n) {
          owner[n] = r;
          w.candidate[n] = candidate;
          w.segment[n] = subdivide ? lengths[j] * len : len;
          const Vec3 p = st.ray.origin + st.ray.direction * (start + offsets[j] * len);
          w.x[n] = p.x;
          w.y[n] = p.y;
          w.z[n] = p.z;
        }
      }
      if (taken > 0) live[still++] = r;
    }
    live.resize(still);
    if (n == 0) break;
    float* o = w.rho.data();
    w.density.eval(w.x.data(), w.y.data(), w.z.data(), n, &o, w.candidate.data());
    select_lit_points(w, n);
    shade_lit_points(w);
    accumulate(w);
  }
  for (const RayState& st : rays) {
    float* p = img.pixel(st.px, st.py);
    p[0] = st.L.x;
    p[1] = st.L.y;
    p[2] = st.L.z;
    p[3] = 1 - st.T;
  }
}

void PacketIntegrator::shade_lit_points(MarchWorker& w) const {
  const std::vector<uint32_t>& lit = w.lit;
  const size_t m = lit.size();
  std::vector<float>& ct = w.ct;
  ct.resize(3 * m);
  if (m == 0) return;
  // Positions, to light the points or to colour them from fields.
  if (!lights_.empty() || !constant_colours_) {
    w.px.resize(m);
    w.py.resize(m);
    w.pz.resize(m);
    for (size_t a = 0; a < m; ++a) {
      w.px[a] = w.x[lit[a]];
      w.py[a] = w.y[lit[a]];
      w.pz[a] = w.z[lit[a]];
    }
  }
  // Emission (channels 0-2) and scattering (3-5): constants are read once, per render.
  auto colour = [&](int c, size_t a) { return constant_colours_ ? (*constant_colours_)[size_t(c)] : w.c[c][a]; };
  if (!constant_colours_) {
    float* co[6];
    for (int c = 0; c < 6; ++c) {
      w.c[c].resize(m);
      co[c] = w.c[c].data();
    }
    w.colors.eval(w.px.data(), w.py.data(), w.pz.data(), m, co);
  }
  for (size_t a = 0; a < m; ++a)
    for (int c = 0; c < 3; ++c) ct[3 * a + size_t(c)] = colour(c, a);
  std::vector<float>& tl = w.tl;
  tl.resize(m);
  for (size_t li = 0; li < lights_.size(); ++li) {
    const Light& l = lights_[li];
    if (s_.shadows == Shadows::Grid) {
      float* to = tl.data();
      sample_grid(*shadow_grids_[li], Interpolation::Cubic, 0, w.px.data(), w.py.data(), w.pz.data(), m, &to);
      // Catmull-Rom may overshoot below 0 beside a shadow's edge: T stays at most 1.
      for (size_t a = 0; a < m; ++a) tl[a] = std::exp(-std::max(tl[a], 0.0f));
    } else {
      light_transmittance(w, l, s_, empty_, m, w.px.data(), w.py.data(), w.pz.data(), tl.data());
    }
    for (size_t a = 0; a < m; ++a) {
      const Vec3 nl = toward_light(l, Vec3(w.px[a], w.py[a], w.pz[a]));
      const float phase = float(s_.phase(double(dot(w.rays[w.owner[lit[a]]].ray.direction, nl))));
      const float g = tl[a] * phase;
      for (int c = 0; c < 3; ++c) ct[3 * a + size_t(c)] += colour(3 + c, a) * l.color[c] * g;
    }
  }
}

// Which points carry density into A.22-A.25, ray by ray and step by step: each
// sub-step's point of a subdivided step, else the step's first point, with the density
// its step's sampling gives it (A.0.2). A ray's steps are taken while its transmissivity
// (updated here exactly as accumulate() will) stays at the threshold or above, so a
// round of several steps stops where one step a round would.
void PacketIntegrator::select_lit_points(MarchWorker& w, size_t n) const {
  const int per_ray = sampler_.points_per_step();
  const float* rho_at = w.rho.data();
  const float kappa = s_.kappa;
  w.lit.clear();
  w.lit_depth.clear();
  w.lit_rho_ds.clear();
  auto light = [&](size_t i, float rho, float ds, float& T) {
    rho = std::max(0.0f, rho);
    if (!(rho > 0)) return;
    const float x = kappa * rho * ds;
    w.lit.push_back(uint32_t(i));
    w.lit_depth.push_back(x);
    w.lit_rho_ds.push_back(rho * ds);
    T *= std::exp(-x);
  };
  for (size_t i = 0; i < n;) {
    const uint32_t r = w.owner[i];
    float T = w.rays[r].T;
    size_t end = i;
    while (end < n && w.owner[end] == r) ++end;
    for (size_t q = i; q < end && !(T < s_.threshold); q += size_t(per_ray)) {
      switch (s_.sampling) {
        case Sampling::Subdivide:
          for (size_t j = q; j < q + size_t(per_ray); ++j) light(j, rho_at[j], w.segment[j], T);
          break;
        case Sampling::Constant: light(q, rho_at[q], w.segment[q], T); break;
        case Sampling::Linear: light(q, 0.5f * (rho_at[q] + rho_at[q + 1]), w.segment[q], T); break;
        case Sampling::Jittered: {
          double sum = 0;
          for (int j = 1; j < per_ray; ++j) sum += rho_at[q + size_t(j)];
          light(q, float(sum / double(per_ray - 1)), w.segment[q], T);
          break;
        }
      }
    }
    i = end;
  }
}

// A.22-A.25 over the lit points, in order; each carries its colour in w.ct.
void PacketIntegrator::accumulate(MarchWorker& w) const {
  const float kappa = s_.kappa;
  for (size_t li = 0; li < w.lit.size(); ++li) {
    RayState& st = w.rays[w.owner[w.lit[li]]];
    const Vec3 c(w.ct[3 * li], w.ct[3 * li + 1], w.ct[3 * li + 2]);
    const float x = w.lit_depth[li];
    st.L += c * (st.T * one_minus_dt_over_kappa(x, kappa, w.lit_rho_ds[li]));
    st.T *= std::exp(-x);
  }
}

}  // namespace felt
