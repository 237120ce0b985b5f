// Packet ray marching: a tile's rays step together so fields are evaluated in batches.
#include "render/renderer.h"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "field/eval_batch.h"
#include "grid/cache.h"
#include "grid/sampler.h"
#include "math/hash_rng.h"
#include "render/empty_space.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/progress.h"

namespace felt {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kTile = 16;

// (1 - exp(-x)) / kappa for optical depth x = kappa * rho * ds, accurate as x -> 0.
inline float one_minus_dt_over_kappa(float x, float kappa, float rho_ds) {
  return kappa > 0 ? float(-std::expm1(-double(x)) / double(kappa)) : rho_ds;
}

// A field program with a per-thread evaluator that times itself.
class TimedEval {
 public:
  explicit TimedEval(const Tape& p) : ev_(p) {}
  void eval(const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z, size_t n,
            float* const* out) {
    if (n == 0) return;
    const auto t = Clock::now();
    ev_.eval(x.data(), y.data(), z.data(), n, out);
    seconds += std::chrono::duration<double>(Clock::now() - t).count();
    samples += n;
  }
  double seconds = 0;
  uint64_t samples = 0;

 private:
  BatchEvaluator ev_;
};

struct Tapes {
  Tape density, colors;
};

// Per-thread state: evaluators and scratch arrays.
struct Worker {
  TimedEval density, colors;
  std::vector<float> x, y, z, rho, c[6], px, py, pz, ct, tl;
  // The light march's own buffers: it runs between the view march's density
  // evaluation and its accumulation, so it must not touch x, y, z or rho.
  std::vector<float> tau, left, lx, ly, lz, lrho;
  std::vector<Vec3> ldir;
  std::vector<size_t> active;
  // Occupied spans of each ray (view rays, then light rays), for empty-space skipping.
  std::vector<EmptySpace::Span> spans, lspans;
  std::vector<int> lk;
  std::vector<uint32_t> lspan, lspan_end;
  std::vector<size_t> owner, lit;
  explicit Worker(const Tapes& p) : density(p.density), colors(p.colors) {}
};

// Moves a march to its next step (k, from `start` = t0 + k ds) whose segment meets an
// occupied span, skipping spans that end before it; false when none is left. The
// spans [span, end) are sorted; without skipping (`spans` null) every step is next.
bool next_occupied_step(const EmptySpace::Span* spans, uint32_t& span, uint32_t end, float t0, float t1, float ds,
                        int& k) {
  for (;;) {
    const float start = t0 + float(k) * ds;
    if (start >= t1) return false;
    if (!spans) return true;
    const float stop = std::min(start + ds, t1);
    while (span < end && spans[span].end < start) ++span;
    if (span == end) return false;
    if (spans[span].begin <= stop) return true;
    k = std::max(k + 1, int(std::floor((spans[span].begin - t0) / ds)));
  }
}

class Marcher {
 public:
  Marcher(const Camera& cam, const std::vector<Light>& lights, const RenderSettings& s,
          const std::vector<GridRef>& shadow_grids, const EmptySpace* empty)
      : cam_(cam), lights_(lights), s_(s), shadow_grids_(shadow_grids), empty_(empty) {}

  // Transmissivity toward light `l` from n points, by marching (midpoint rule).
  void light_transmittance(Worker& w, const Light& l, size_t n, const float* x, const float* y, const float* z,
                           float* t_out) {
    const float ds = s_.shadow_step.value_or(s_.step);
    w.tau.assign(n, 0.0f);
    w.left.resize(n);
    w.lk.assign(n, 0);
    w.lspan.assign(n, 0);
    w.lspan_end.assign(n, 0);
    w.lspans.clear();
    std::vector<Vec3>& dir = w.ldir;
    dir.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const Vec3 p(x[i], y[i], z[i]);
      Vec3 d;
      float dist;
      if (l.kind == Light::Kind::Directional) {
        d = -l.direction;
        dist = 1e30f;
      } else {
        d = l.position - p;
        dist = length(d);
        d = dist > 0 ? d / dist : Vec3(0, 0, 1);
      }
      float t0, t1;
      const bool hit = intersect(s_.bounds, {p, d}, t0, t1);
      w.left[i] = hit ? std::max(0.0f, std::min(t1, dist)) : 0.0f;
      dir[i] = d;
      if (empty_) {
        w.lspan[i] = uint32_t(w.lspans.size());
        empty_->occupied(p, d, 0.0f, w.left[i], w.lspans);
        w.lspan_end[i] = uint32_t(w.lspans.size());
      }
    }
    const EmptySpace::Span* spans = empty_ ? w.lspans.data() : nullptr;
    std::vector<size_t>& active = w.active;
    for (;;) {
      active.clear();
      w.lx.clear();
      w.ly.clear();
      w.lz.clear();
      for (size_t i = 0; i < n; ++i) {
        if (w.lk[i] < 0) continue;  // done
        if (w.tau[i] > 30 || !next_occupied_step(spans, w.lspan[i], w.lspan_end[i], 0.0f, w.left[i], ds, w.lk[i])) {
          w.lk[i] = -1;  // opaque, or past the volume
          continue;
        }
        const float start = float(w.lk[i]) * ds;
        const float mid = start + 0.5f * std::min(ds, w.left[i] - start);
        active.push_back(i);
        w.lx.push_back(x[i] + dir[i].x * mid);
        w.ly.push_back(y[i] + dir[i].y * mid);
        w.lz.push_back(z[i] + dir[i].z * mid);
      }
      if (active.empty()) break;
      w.lrho.resize(active.size());
      float* o = w.lrho.data();
      w.density.eval(w.lx, w.ly, w.lz, active.size(), &o);
      for (size_t a = 0; a < active.size(); ++a) {
        const size_t i = active[a];
        const float len = std::min(ds, w.left[i] - float(w.lk[i]) * ds);
        w.tau[i] += s_.kappa * std::max(0.0f, w.lrho[a]) * len;
        ++w.lk[i];
      }
    }
    for (size_t i = 0; i < n; ++i) t_out[i] = std::exp(-w.tau[i]);
  }

  void shade_tile(Worker& w, int tx, int ty, Image& img) {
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
    const int S = (s_.sampling == Sampling::Jittered || s_.sampling == Sampling::Subdivide) ? std::max(1, s_.samples) : 1;
    // Points evaluated per step of each ray: Constant 1; Linear 2 (both ends);
    // Jittered 1 + S (colour at the start, S densities); Subdivide S (sub-step starts).
    const int per_ray = s_.sampling == Sampling::Constant ? 1
                        : s_.sampling == Sampling::Linear ? 2
                        : s_.sampling == Sampling::Jittered ? 1 + S
                                                            : S;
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
        sample_offsets(st.px, st.py, st.k, S, offsets.data(), lengths.data());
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
      w.density.eval(w.x, w.y, w.z, n, &o);
      // Colour and light only where the segment carries density.
      lit.clear();
      for (size_t i = 0; i < n; ++i) {
        const size_t j = i % size_t(per_ray);
        const bool colour_point = s_.sampling == Sampling::Subdivide || j == 0;
        if (!colour_point) continue;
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
        w.colors.eval(w.px, w.py, w.pz, lit.size(), co);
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
            light_transmittance(w, l, lit.size(), w.px.data(), w.py.data(), w.pz.data(), tl.data());
          }
          for (size_t a = 0; a < lit.size(); ++a) {
            const Vec3 p(w.px[a], w.py[a], w.pz[a]);
            const Vec3 nl = l.kind == Light::Kind::Directional ? -l.direction : normalize(l.position - p);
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
        if (s_.sampling == Sampling::Subdivide) sample_offsets(st.px, st.py, st.k, S, offsets.data(), lengths.data());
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

 private:
  // Where the evaluation points of step k of pixel (px, py) lie in the step, as
  // fractions, and for Subdivide the length of each sub-step. Random numbers are
  // hashes of (seed, pixel, step, sample): deterministic for any thread count.
  void sample_offsets(int px, int py, int k, int S, float* off, float* len) const {
    switch (s_.sampling) {
      case Sampling::Constant: off[0] = 0; len[0] = 1; return;
      case Sampling::Linear: off[0] = 0; off[1] = 1; return;
      case Sampling::Jittered:
        off[0] = 0;
        for (int j = 0; j < S; ++j)
          off[1 + j] = unit_float(hash32(s_.seed, uint32_t(py * 65536 + px), uint32_t(k), uint32_t(j)));
        return;
      case Sampling::Subdivide: {
        off[0] = 0;
        for (int j = 1; j < S; ++j)
          off[j] = unit_float(hash32(s_.seed, uint32_t(py * 65536 + px), uint32_t(k), uint32_t(j)));
        std::sort(off + 1, off + S);
        for (int j = 0; j < S; ++j) len[j] = (j + 1 < S ? off[j + 1] : 1.0f) - off[j];
        return;
      }
    }
  }

  const Camera& cam_;
  const std::vector<Light>& lights_;
  const RenderSettings& s_;
  const std::vector<GridRef>& shadow_grids_;
  const EmptySpace* empty_;  // null: march every step
};

void check_settings(const RenderSettings& s, const RenderInputs& in) {
  if (!in.density.valid() || in.density.type() != FieldType::Scalar) throw Error("render: density must be a scalarfield");
  if (!in.emission.valid() || in.emission.type() != FieldType::Vector) throw Error("render: emission must be a colorfield");
  if (!in.scattering.valid() || in.scattering.type() != FieldType::Vector) throw Error("render: scattering must be a colorfield");
  if (!(s.kappa >= 0) || !std::isfinite(s.kappa)) throw Error("render: kappa must be finite and non-negative");
  if (!(s.step > 0) || !std::isfinite(s.step)) throw Error("render: step must be positive");
  if (s.shadow_step && !(*s.shadow_step > 0 && std::isfinite(*s.shadow_step))) throw Error("render: shadow step must be positive");
  if (s.samples < 1 || s.samples > 256) throw Error("render: samples must be between 1 and 256");
  if (s.shadow_resolution < 2 || s.shadow_resolution > 2048) throw Error("render: shadow resolution must be between 2 and 2048");
  if (!(s.threshold >= 0 && s.threshold < 1)) throw Error("render: threshold must be in [0, 1)");
  // A march longer than 10^7 steps per ray is a mistake, not a render.
  const Vec3 l = s.bounds.lengths();
  if (double(length(l)) / double(s.step) > 1e7) throw Error("render: step is absurdly small for the bounds (more than 10^7 steps per ray)");
  if (s.shadow_step && double(length(l)) / double(*s.shadow_step) > 1e7)
    throw Error("render: shadow step is absurdly small for the bounds (more than 10^7 steps per light ray)");
}

}  // namespace

bool intersect(const Domain& box, const Ray& ray, float& t0, float& t1) {
  const Vec3 o = box.to_local(ray.origin);
  const Vec3 d = ray.direction * box.rotation();
  float lo = 0, hi = 1e30f;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-12f) {
      // Parallel to a face: inside if between the faces, with a little slack so a point
      // on a face (a march sample at the entry, say) counts as inside.
      const float slack = 1e-5f * box.lengths()[a];
      if (o[a] < -slack || o[a] > box.lengths()[a] + slack) return false;
      continue;
    }
    float ta = (0 - o[a]) / d[a], tb = (box.lengths()[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    lo = std::max(lo, ta);
    hi = std::min(hi, tb);
  }
  t0 = lo;
  t1 = hi;
  return hi > lo;
}

Image render(const Camera& camera, const RenderInputs& in, const std::vector<Light>& lights,
             const RenderSettings& s, RenderStats* stats) {
  check_settings(s, in);
  const auto start = Clock::now();
  Tapes tapes{compile({in.density}), compile({in.emission, in.scattering})};
  // Blocks of about eight march steps: fine enough to hug a cloud, coarse enough that a
  // ray crosses few of them.
  std::optional<EmptySpace> empty;
  if (s.skip_empty) empty.emplace(tapes.density, s.bounds, 8 * s.step);
  const EmptySpace* skip = empty ? &*empty : nullptr;

  // T_L grids per light (the production path of ch. 1.1).
  std::vector<GridRef> shadow_grids;
  PerThread<Worker> workers([&] { return Worker(tapes); });
  if (s.shadows == Shadows::Grid && !lights.empty()) {
    const Domain& sd = s.shadow_domain ? *s.shadow_domain : s.bounds;
    const Vec3 l = sd.lengths();
    const float h = std::max({l.x, l.y, l.z}) / float(s.shadow_resolution);
    const Domain grid_domain(sd.origin(), l, sd.orientation(), Vec3(h, h, h));
    Marcher m(camera, lights, s, shadow_grids, skip);
    const float read_reach = 1.75f * h + 1.01f * s.step;
    constexpr int64_t kChunk = 256;
    const int64_t chunks_per_light = (grid_domain.cell_count() + kChunk - 1) / kChunk;
    Progress progress("shadows", chunks_per_light * int64_t(lights.size()), s.progress);
    for (const Light& light : lights) {
      auto g = std::make_shared<GridData>(grid_domain, 1, 1.0f);
      const int64_t total = grid_domain.cell_count();
      const int64_t nx = grid_domain.cells()[0], ny = grid_domain.cells()[1];
      float* out = g->mutable_data();
      for_each_batch(total, kChunk, workers, [&](Worker& w, int64_t begin, int64_t end) {
        std::vector<float> x, y, z, t;
        std::vector<int64_t> cells;
        for (int64_t cell = begin; cell != end; ++cell) {
          const Vec3 p = grid_domain.cell_center(cell % nx, (cell / nx) % ny, cell / (nx * ny));
          // The grid is read only at lit points, which lie within a step of occupied
          // blocks, by a kernel one cell wide: other cells keep T = 1, unread.
          if (skip && !skip->occupied_near(p, read_reach)) continue;
          cells.push_back(cell);
          x.push_back(p.x);
          y.push_back(p.y);
          z.push_back(p.z);
        }
        t.resize(cells.size());
        m.light_transmittance(w, light, cells.size(), x.data(), y.data(), z.data(), t.data());
        for (size_t q = 0; q < cells.size(); ++q) out[cells[size_t(q)]] = t[q];
      }, &progress);
      shadow_grids.push_back(g);
    }
  }

  Image img;
  img.width = camera.width();
  img.height = camera.height();
  img.rgba.assign(size_t(img.width) * size_t(img.height) * 4, 0.0f);
  Marcher marcher(camera, lights, s, shadow_grids, skip);
  const int tiles_x = (img.width + kTile - 1) / kTile, tiles_y = (img.height + kTile - 1) / kTile;
  const int tiles = tiles_x * tiles_y;
  Progress progress("render", tiles, s.progress);
  for_each_batch(tiles, 1, workers, [&](Worker& w, int64_t t, int64_t) {
    marcher.shade_tile(w, int(t % tiles_x), int(t / tiles_x), img);
  }, &progress);
  if (stats) {
    stats->empty_fraction = empty ? empty->empty_fraction() : 0.0;
    stats->seconds = std::chrono::duration<double>(Clock::now() - start).count();
    for (const Worker& w : workers) {
      stats->field_seconds += w.density.seconds + w.colors.seconds;
      stats->samples += w.density.samples;
    }
  }
  return img;
}

}  // namespace felt
