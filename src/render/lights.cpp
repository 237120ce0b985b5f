// T_L by exact marches toward the lights, and the shadow bake.
#include "render/lights.h"

#include <algorithm>
#include <cmath>

#include "render/ray_box.h"
#include "render/step_sampling.h"
#include "util/progress.h"

namespace felt {

Vec3 toward_light(const Light& l, const Vec3& p) {
  return l.kind == Light::Kind::Directional ? -l.direction : normalize(l.position - p);
}

void light_optical_depth(MarchWorker& w, const Light& l, const RenderSettings& s, const EmptySpace* empty, size_t n,
                         const float* x, const float* y, const float* z, float* tau_out) {
  const float ds = s.shadow_step.value_or(s.step);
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
    const bool hit = intersect(s.bounds, {p, d}, t0, t1);
    w.left[i] = hit ? std::max(0.0f, std::min(t1, dist)) : 0.0f;
    dir[i] = d;
    if (empty) {
      w.lspan[i] = uint32_t(w.lspans.size());
      empty->occupied(p, d, 0.0f, w.left[i], w.lspans);
      w.lspan_end[i] = uint32_t(w.lspans.size());
    }
  }
  const EmptySpace::Span* spans = empty ? w.lspans.data() : nullptr;
  // Each round takes up to kSteps next steps of every ray still marching, so that a
  // zone's pruned tape gets a ray's several points in it at once, not one (the batch
  // interpreter's cost per instruction is mostly its dispatch when a zone has few
  // points). The steps are summed in order, and a ray stops where it did one step at a
  // time (at tau > 30): the same bits, at the cost of evaluating at most kSteps - 1
  // steps past an opaque point.
  constexpr int kSteps = 16;
  constexpr int kExhausted = -2;           // no step left after this round's
  std::vector<size_t>& active = w.active;  // per point, its ray
  w.lstep.clear();
  for (;;) {
    active.clear();
    w.lx.clear();
    w.ly.clear();
    w.lz.clear();
    w.lcandidate.clear();
    w.lstep.clear();
    for (size_t i = 0; i < n; ++i) {
      if (w.lk[i] < 0) continue;  // done
      if (w.tau[i] > 30) {        // opaque
        w.lk[i] = -1;
        continue;
      }
      for (int taken = 0; taken < kSteps; ++taken) {
        if (!next_occupied_step(spans, w.lspan[i], w.lspan_end[i], 0.0f, w.left[i], ds, w.lk[i])) {
          w.lk[i] = taken == 0 ? -1 : kExhausted;  // past the volume
          break;
        }
        const float start = float(w.lk[i]) * ds;
        const float mid = start + 0.5f * std::min(ds, w.left[i] - start);
        active.push_back(i);
        w.lstep.push_back(w.lk[i]);
        w.lx.push_back(x[i] + dir[i].x * mid);
        w.ly.push_back(y[i] + dir[i].y * mid);
        w.lz.push_back(z[i] + dir[i].z * mid);
        w.lcandidate.push_back(spans && spans[w.lspan[i]].special);
        ++w.lk[i];
      }
    }
    if (active.empty()) break;
    w.lrho.resize(active.size());
    float* o = w.lrho.data();
    w.density.eval(w.lx.data(), w.ly.data(), w.lz.data(), active.size(), &o, w.lcandidate.data());
    for (size_t a = 0; a < active.size(); ++a) {
      const size_t i = active[a];
      if (w.tau[i] > 30) continue;  // opaque before this step
      const float len = std::min(ds, w.left[i] - float(w.lstep[a]) * ds);
      w.tau[i] += s.kappa * std::max(0.0f, w.lrho[a]) * len;
    }
    for (size_t i = 0; i < n; ++i)
      if (w.lk[i] == kExhausted) w.lk[i] = -1;
  }
  std::copy(w.tau.begin(), w.tau.begin() + ptrdiff_t(n), tau_out);
}

void light_transmittance(MarchWorker& w, const Light& l, const RenderSettings& s, const EmptySpace* empty, size_t n,
                         const float* x, const float* y, const float* z, float* t_out) {
  light_optical_depth(w, l, s, empty, n, x, y, z, t_out);
  for (size_t i = 0; i < n; ++i) t_out[i] = std::exp(-t_out[i]);
}

std::vector<GridRef> bake_shadow_grids(const std::vector<Light>& lights, const RenderSettings& s,
                                       const EmptySpace* empty, PerThread<MarchWorker>& workers) {
  std::vector<GridRef> shadow_grids;
  const Domain& sd = s.shadow_domain ? *s.shadow_domain : s.bounds;
  const Vec3 l = sd.lengths();
  const float h = std::max({l.x, l.y, l.z}) / float(s.shadow_resolution);
  const Domain grid_domain(sd.origin(), l, sd.orientation(), Vec3(h, h, h));
  // Lit points read the grid by a Catmull-Rom kernel: centres up to two cells away on
  // each axis (2 sqrt 3 h < 3.5 h), from points a step beyond occupied zones at most.
  const float read_reach = 3.5f * h + 1.01f * s.step;
  constexpr int64_t kChunk = 256;
  const int64_t chunks_per_light = (grid_domain.cell_count() + kChunk - 1) / kChunk;
  Progress progress("shadows", chunks_per_light * int64_t(lights.size()), s.progress);
  for (const Light& light : lights) {
    auto g = std::make_shared<GridData>(grid_domain, 1, 0.0f);
    const int64_t total = grid_domain.cell_count();
    const int64_t nx = grid_domain.cells()[0], ny = grid_domain.cells()[1];
    float* out = g->mutable_data();
    for_each_batch(
        total, kChunk, workers,
        [&](MarchWorker& w, int64_t begin, int64_t end) {
          std::vector<float> x, y, z, t;
          std::vector<int64_t> cells;
          for (int64_t cell = begin; cell != end; ++cell) {
            const Vec3 p = grid_domain.cell_center(cell % nx, (cell / nx) % ny, cell / (nx * ny));
            // The grid is read only at lit points, which lie within a step of occupied
            // zones: other cells keep optical depth 0, unread.
            if (empty && !empty->occupied_near(p, read_reach)) continue;
            cells.push_back(cell);
            x.push_back(p.x);
            y.push_back(p.y);
            z.push_back(p.z);
          }
          t.resize(cells.size());
          light_optical_depth(w, light, s, empty, cells.size(), x.data(), y.data(), z.data(), t.data());
          for (size_t q = 0; q < cells.size(); ++q) out[cells[size_t(q)]] = t[q];
        },
        &progress);
    shadow_grids.push_back(g);
  }
  return shadow_grids;
}

}  // namespace felt
