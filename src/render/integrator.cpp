// The packet march of a tile.
#include "render/integrator.h"

#include <algorithm>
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

PacketIntegrator::PacketIntegrator(const Camera& camera, const std::vector<Light>& lights, const RenderSettings& settings,
                                   const std::vector<GridRef>& shadow_grids, const EmptySpace* empty)
    : cam_(camera), lights_(lights), s_(settings), shadow_grids_(shadow_grids), empty_(empty),
      sampler_(settings.sampling, settings.samples, settings.seed) {}

void PacketIntegrator::shade_tile(MarchWorker& w, int tx, int ty, Image& img) const {
  const int x0 = tx * kTile, y0 = ty * kTile;
  const int x1 = std::min(x0 + kTile, img.width), y1 = std::min(y0 + kTile, img.height);
  struct RayState {
    Ray ray;
    float t0 = 0, t1 = 0, T = 1;
    Vec3 L;
    int px, py;
    int k = 0;                        // the next step
    uint32_t span = 0, span_end = 0;  // its occupied spans in w.spans
    bool alive = false;
  };
  std::vector<RayState> rays;
  w.spans.clear();
  for (int py = y0; py < y1; ++py)
    for (int px = x0; px < x1; ++px) {
      RayState r;
      r.ray = cam_.ray(float(px) + 0.5f, float(py) + 0.5f);
      r.px = px;
      r.py = py;
      r.alive = intersect(s_.bounds, r.ray, r.t0, r.t1) && r.t1 > r.t0;
      if (r.alive && empty_) {
        r.span = uint32_t(w.spans.size());
        empty_->occupied(r.ray.origin, r.ray.direction, r.t0, r.t1, w.spans);
        r.span_end = uint32_t(w.spans.size());
      }
      rays.push_back(r);
    }
  const EmptySpace::Span* spans = empty_ ? w.spans.data() : nullptr;
  const int per_ray = sampler_.points_per_step();
  std::vector<float> offsets(static_cast<size_t>(per_ray)), lengths(static_cast<size_t>(per_ray));
  std::vector<size_t>& owner = w.owner;
  std::vector<size_t>& lit = w.lit;
  for (;;) {
    owner.clear();
    w.x.clear();
    w.y.clear();
    w.z.clear();
    for (size_t r = 0; r < rays.size(); ++r) {
      RayState& st = rays[r];
      if (!st.alive) continue;
      if (!next_occupied_step(spans, st.span, st.span_end, st.t0, st.t1, s_.step, st.k)) {
        st.alive = false;
        continue;
      }
      const float start = st.t0 + float(st.k) * s_.step;
      const float len = std::min(s_.step, st.t1 - start);
      sampler_.offsets(st.px, st.py, st.k, offsets.data(), lengths.data());
      for (int j = 0; j < per_ray; ++j) {
        owner.push_back(r);
        const Vec3 p = st.ray.origin + st.ray.direction * (start + offsets[size_t(j)] * len);
        w.x.push_back(p.x);
        w.y.push_back(p.y);
        w.z.push_back(p.z);
      }
    }
    if (owner.empty()) break;
    const size_t n = owner.size();
    w.rho.resize(n);
    float* o = w.rho.data();
    w.density.eval(w.x.data(), w.y.data(), w.z.data(), n, &o);
    // Colour and light only where the segment carries density.
    lit.clear();
    for (size_t i = 0; i < n; ++i) {
      if (!sampler_.colour_point(int(i % size_t(per_ray)))) continue;
      bool any = false;
      const size_t first = i, count = s_.sampling == Sampling::Subdivide ? 1 : size_t(per_ray);
      for (size_t q = first; q < first + count; ++q) any |= w.rho[q] > 0;
      if (any) lit.push_back(i);
    }
    std::vector<float>& ct = w.ct;
    ct.assign(lit.size() * 3, 0.0f);
    if (!lit.empty()) {
      w.px.resize(lit.size());
      w.py.resize(lit.size());
      w.pz.resize(lit.size());
      for (size_t a = 0; a < lit.size(); ++a) {
        w.px[a] = w.x[lit[a]];
        w.py[a] = w.y[lit[a]];
        w.pz[a] = w.z[lit[a]];
      }
      float* co[6];
      for (int c = 0; c < 6; ++c) {
        w.c[c].resize(lit.size());
        co[c] = w.c[c].data();
      }
      w.colors.eval(w.px.data(), w.py.data(), w.pz.data(), lit.size(), co);
      std::vector<float>& tl = w.tl;
      tl.resize(lit.size());
      for (size_t a = 0; a < lit.size(); ++a)
        for (int c = 0; c < 3; ++c) ct[3 * a + size_t(c)] = w.c[c][a];
      for (size_t li = 0; li < lights_.size(); ++li) {
        const Light& l = lights_[li];
        if (s_.shadows == Shadows::Grid) {
          float* to = tl.data();
          sample_grid(*shadow_grids_[li], Interpolation::Linear, 0, w.px.data(), w.py.data(), w.pz.data(), lit.size(), &to);
        } else {
          light_transmittance(w, l, s_, empty_, lit.size(), w.px.data(), w.py.data(), w.pz.data(), tl.data());
        }
        for (size_t a = 0; a < lit.size(); ++a) {
          const Vec3 p(w.px[a], w.py[a], w.pz[a]);
          const Vec3 nl = toward_light(l, p);
          const float phase = float(s_.phase(double(dot(rays[owner[lit[a]]].ray.direction, nl))));
          const float g = tl[a] * phase;
          for (int c = 0; c < 3; ++c) ct[3 * a + size_t(c)] += w.c[3 + c][a] * l.color[c] * g;
        }
      }
    }
    // Accumulate (A.22-A.25).
    size_t li = 0;
    for (size_t i = 0; i < n; i += size_t(per_ray)) {
      RayState& st = rays[owner[i]];
      const float start = st.t0 + float(st.k) * s_.step;
      const float len = std::min(s_.step, st.t1 - start);
      if (s_.sampling == Sampling::Subdivide) sampler_.offsets(st.px, st.py, st.k, offsets.data(), lengths.data());
      auto colour_of = [&](size_t point, Vec3& c) {
        if (li < lit.size() && lit[li] == point) {
          c = Vec3(ct[3 * li], ct[3 * li + 1], ct[3 * li + 2]);
          ++li;
          return true;
        }
        return false;
      };
      if (s_.sampling == Sampling::Subdivide) {
        for (int j = 0; j < per_ray; ++j) {
          const float rho = std::max(0.0f, w.rho[i + size_t(j)]);
          const float ds = lengths[size_t(j)] * len;
          Vec3 c;
          if (!colour_of(i + size_t(j), c) || rho == 0) continue;
          const float x = s_.kappa * rho * ds;
          st.L += c * (st.T * one_minus_dt_over_kappa(x, s_.kappa, rho * ds));
          st.T *= std::exp(-x);
        }
      } else {
        float rho;
        if (s_.sampling == Sampling::Constant) rho = w.rho[i];
        else if (s_.sampling == Sampling::Linear) rho = 0.5f * (w.rho[i] + w.rho[i + 1]);
        else {
          double sum = 0;
          for (int j = 1; j < per_ray; ++j) sum += w.rho[i + size_t(j)];
          rho = float(sum / double(per_ray - 1));
        }
        rho = std::max(0.0f, rho);
        Vec3 c;
        if (colour_of(i, c) && rho > 0) {
          const float x = s_.kappa * rho * len;
          st.L += c * (st.T * one_minus_dt_over_kappa(x, s_.kappa, rho * len));
          st.T *= std::exp(-x);
        }
      }
      if (st.T < s_.threshold) st.alive = false;
      ++st.k;
    }
  }
  for (const RayState& st : rays) {
    float* p = img.pixel(st.px, st.py);
    p[0] = st.L.x;
    p[1] = st.L.y;
    p[2] = st.L.z;
    p[3] = 1 - st.T;
  }
}

}  // namespace felt
