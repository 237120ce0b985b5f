// Closest points on triangles (by the Voronoi regions of the vertices, edges and face),
// found through a uniform grid.
#include "geom/closest_point.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"

namespace felt {

std::array<float, 3> closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};  // beyond a
  const Vec3 bp = p - b;
  const float d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};  // beyond b
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {  // facing edge ab
    const float t = d1 / (d1 - d3);
    return {1 - t, t, 0};
  }
  const Vec3 cp = p - c;
  const float d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};  // beyond c
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {  // facing edge ac
    const float t = d2 / (d2 - d6);
    return {1 - t, 0, t};
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {  // facing edge bc
    const float t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - t, t};
  }
  const float denom = va + vb + vc;    // inside the face
  if (!(denom > 0)) return {1, 0, 0};  // a degenerate triangle: its first vertex
  const float v = vb / denom, w = vc / denom;
  return {1 - v - w, v, w};
}

TriangleLocator::TriangleLocator(const Mesh& mesh) : mesh_(mesh) {
  if (mesh.triangles.empty()) throw Error("attribute transfer: the reference shape has no triangles");
  Vec3 lo(INFINITY), hi(-INFINITY);
  for (const Vec3& v : mesh.vertices)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  const Vec3 size = hi - lo;
  const double volume =
      std::max(1e-30, double(std::max(size.x, 1e-6f)) * std::max(size.y, 1e-6f) * std::max(size.z, 1e-6f));
  cell_ = float(std::cbrt(volume / double(mesh.triangles.size())));
  cell_ = std::max({cell_, 1e-6f * std::max({size.x, size.y, size.z, 1.0f})});
  lo_ = lo;
  for (int a = 0; a < 3; ++a) n_[size_t(a)] = std::clamp<int64_t>(int64_t(size[a] / cell_) + 1, 1, 1024);
  // Count, then fill (compressed rows).
  std::vector<std::array<int64_t, 6>> spans(mesh.triangles.size());
  start_.assign(size_t(n_[0] * n_[1] * n_[2] + 1), 0);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    std::array<int64_t, 6>& s = spans[t];
    for (int a = 0; a < 3; ++a) {
      float mn = INFINITY, mx = -INFINITY;
      for (uint32_t v : mesh.triangles[t])
        mn = std::min(mn, mesh.vertices[v][a]), mx = std::max(mx, mesh.vertices[v][a]);
      s[size_t(a)] = cell_of(mn, a);
      s[size_t(a) + 3] = cell_of(mx, a);
    }
    for (int64_t k = s[2]; k <= s[5]; ++k)
      for (int64_t j = s[1]; j <= s[4]; ++j)
        for (int64_t i = s[0]; i <= s[3]; ++i) ++start_[size_t((k * n_[1] + j) * n_[0] + i) + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  items_.resize(start_.back());
  std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const std::array<int64_t, 6>& s = spans[t];
    for (int64_t k = s[2]; k <= s[5]; ++k)
      for (int64_t j = s[1]; j <= s[4]; ++j)
        for (int64_t i = s[0]; i <= s[3]; ++i) items_[fill[size_t((k * n_[1] + j) * n_[0] + i)]++] = uint32_t(t);
  }
}

int64_t TriangleLocator::cell_of(float x, int axis) const {
  return std::clamp<int64_t>(int64_t(std::floor((x - lo_[axis]) / cell_)), 0, n_[size_t(axis)] - 1);
}

SurfacePoint TriangleLocator::closest(const Vec3& p) const {
  SurfacePoint best;
  best.distance2 = INFINITY;
  const int64_t ci = cell_of(p.x, 0), cj = cell_of(p.y, 1), ck = cell_of(p.z, 2);
  // How far p lies outside the grid's box: shells nearer than that hold nothing closer.
  float outside2 = 0;
  for (int a = 0; a < 3; ++a) {
    const float below = lo_[a] - p[a], above = p[a] - (lo_[a] + float(n_[size_t(a)]) * cell_);
    const float d = std::max({0.0f, below, above});
    outside2 += d * d;
  }
  const int64_t most = std::max({n_[0], n_[1], n_[2]});
  for (int64_t r = 0; r <= most; ++r) {
    // Every point in shell r is at least (r - 1) cells from p (p's own cell is shell 0).
    if (r > 0) {
      const float reach = float(r - 1) * cell_;
      if (reach * reach + outside2 > best.distance2) break;
    }
    for (int64_t k = std::max<int64_t>(ck - r, 0); k <= std::min(ck + r, n_[2] - 1); ++k)
      for (int64_t j = std::max<int64_t>(cj - r, 0); j <= std::min(cj + r, n_[1] - 1); ++j)
        for (int64_t i = std::max<int64_t>(ci - r, 0); i <= std::min(ci + r, n_[0] - 1); ++i) {
          if (std::max({std::abs(i - ci), std::abs(j - cj), std::abs(k - ck)}) != r) continue;  // the shell only
          const size_t c = size_t((k * n_[1] + j) * n_[0] + i);
          for (uint32_t q = start_[c]; q < start_[c + 1]; ++q) {
            const uint32_t t = items_[q];
            const auto& tri = mesh_.triangles[t];
            const Vec3 &a = mesh_.vertices[tri[0]], &b = mesh_.vertices[tri[1]], &cc = mesh_.vertices[tri[2]];
            const std::array<float, 3> w = closest_on_triangle(p, a, b, cc);
            const Vec3 x = w[0] * a + w[1] * b + w[2] * cc;
            const float d2 = dot(x - p, x - p);
            // Ties go to the lower triangle index, so the answer does not depend on
            // the order cells are visited in.
            if (d2 < best.distance2 || (d2 == best.distance2 && t < best.triangle)) best = {t, w, x, d2};
          }
        }
  }
  return best;
}

}  // namespace felt
