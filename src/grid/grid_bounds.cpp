// Box queries over brick minima and maxima.
#include "grid/grid_bounds.h"

#include <algorithm>
#include <cmath>

namespace felt {

namespace {
constexpr size_t kMostPatchValues = size_t(1) << 24;  // 256^3 scalars: bounded in well under a second
}  // namespace

Interval grid_value_bounds(const GridData& g, Interpolation interpolation, int c, Interval x, Interval y, Interval z,
                           bool& nan) {
  const bool extrapolates = g.outside() == Outside::Extrapolate;
  // Cubic reads of not too large a grid are bounded patch by patch (Bernstein hulls,
  // tight); larger ones from their cells' range widened by the kernel's overshoot.
  const bool patches = interpolation == Interpolation::Cubic && !extrapolates && g.value_count() <= kMostPatchValues;
  const GridData::Bricks& b = patches ? g.patch_bricks() : g.bricks();
  nan = b.has_nan;
  const Domain::Affine& t = g.world_to_index();
  const Interval p[3] = {x, y, z};
  const int64_t n[3] = {g.nx(), g.ny(), g.nz()};
  // The box in index space (u = A p + b over the box's corners), then the cells whose
  // values the interpolant can weigh there: trilinear reads floor(u) and floor(u) + 1,
  // Catmull-Rom one more on each side.
  const int64_t reach = interpolation == Interpolation::Cubic ? 2 : 1;
  int64_t lo[3], hi[3];
  bool outside = false, whole = g.periodic();
  float beyond = 0;  // extrapolating: how many cells the box reaches beyond the hull, summed over axes
  for (int i = 0; i < 3; ++i) {
    // Plain float arithmetic, then a thousandth of a cell each way for its rounding.
    float ulo = t.b[i], uhi = t.b[i];
    for (int j = 0; j < 3; ++j) {
      const float a = t.a.m[i][j], e0 = a * p[j].lo, e1 = a * p[j].hi;
      ulo += std::min(e0, e1);
      uhi += std::max(e0, e1);
    }
    const Interval u(ulo - 1e-3f - 1e-6f * std::fabs(ulo), uhi + 1e-3f + 1e-6f * std::fabs(uhi));
    if (!std::isfinite(u.lo) || !std::isfinite(u.hi)) {
      outside = true;  // NaN or infinite positions read the background
      whole = true;
      continue;
    }
    if (patches) {
      // The patches the box meets: u held to the centres' hull (beyond it, within the
      // domain, the value is the outermost patch's edge).
      const int64_t np = std::max<int64_t>(n[i] - 1, 1);
      lo[i] = std::clamp<int64_t>(int64_t(std::floor(std::clamp(u.lo, 0.0f, float(n[i] - 1)))), 0, np - 1);
      hi[i] = std::clamp<int64_t>(int64_t(std::floor(std::clamp(u.hi, 0.0f, float(n[i] - 1)))), 0, np - 1);
    } else {
      lo[i] = std::clamp<int64_t>(int64_t(std::floor(std::max(u.lo, -1.0f))) - reach + 1, 0, n[i] - 1);
      hi[i] = std::clamp<int64_t>(int64_t(std::floor(std::min(u.hi, float(n[i])))) + reach, 0, n[i] - 1);
    }
    if (extrapolates) {
      // Beyond the hull of the centres the value is v(q) + sum d_a slope_a(q), q in the
      // hull: the cells read are those of the box clamped to it, whatever its reach.
      beyond += n[i] == 1 ? 0.0f : std::max({0.0f, -u.lo, u.hi - float(n[i] - 1)});
      continue;
    }
    // A periodic grid has no outside: every finite position reads its cells.
    if (!g.periodic() && (u.lo < -0.5f || u.hi > float(n[i]) - 0.5f)) outside = true;
    if (u.hi < -0.5f || u.lo > float(n[i]) - 0.5f) hi[i] = lo[i] - 1;  // misses the domain on this axis
  }
  if (extrapolates && whole) return Interval::everything();  // an infinite box reaches every value
  if (whole)
    for (int i = 0; i < 3; ++i) {
      lo[i] = 0;
      hi[i] = patches && !g.periodic() ? std::max<int64_t>(n[i] - 1, 1) - 1 : n[i] - 1;
    }
  float vlo = INFINITY, vhi = -INFINITY;
  if (lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2]) {
    // The finest level at which the box spans at most 10 bricks per axis.
    size_t level = 0;
    auto span = [&](const GridData::BrickLevel& L, int a) { return hi[a] / L.cells - lo[a] / L.cells + 1; };
    while (level + 1 < b.levels.size() &&
           (span(b.levels[level], 0) > 10 || span(b.levels[level], 1) > 10 || span(b.levels[level], 2) > 10))
      ++level;
    const GridData::BrickLevel& L = b.levels[level];
    const int64_t K = L.cells;
    const int nc = g.components();
    for (int64_t bk = lo[2] / K; bk <= hi[2] / K; ++bk)
      for (int64_t bj = lo[1] / K; bj <= hi[1] / K; ++bj)
        for (int64_t bi = lo[0] / K; bi <= hi[0] / K; ++bi) {
          const size_t at = size_t(((bk * L.ny + bj) * L.nx + bi) * nc + c);
          vlo = std::min(vlo, L.lo[at]);
          vhi = std::max(vhi, L.hi[at]);
        }
    const float range = vhi - vlo;
    if (interpolation == Interpolation::Cubic && !patches && vhi >= vlo) {
      vlo -= 0.5f * range;
      vhi += 0.5f * range;
    }
    if (extrapolates && beyond > 0) {
      // A trilinear slope per cell is a difference of two values in [vlo, vhi]. A
      // Catmull-Rom one has derivative weights summing to 0 whose magnitudes (ghosts
      // folded in) sum to at most 3, times other axes' weights of magnitude sum <= 1.25
      // each: at most 2.35 times the range; 4 leaves room for rounding.
      const float slope = (interpolation == Interpolation::Cubic ? 4.0f : 1.0f) * range;
      vlo -= beyond * slope;
      vhi += beyond * slope;
    }
  }
  if (outside || !(vhi >= vlo)) {
    vlo = std::min(vlo, g.background(c));
    vhi = std::max(vhi, g.background(c));
  }
  // The interpolation's own rounding: a few ulps of the largest magnitude. Trilinear
  // weights are non-negative and its lerps a + f (b - a) keep the sign their inputs
  // share, so a bound of exactly 0 (a level set's empty outside, say) stays exact.
  // Trilinear lerps of equal values give that value exactly, so a constant stays exact
  // (a clamped band's far side, a brick plan can then decide); Catmull-Rom's weights
  // need not sum to exactly 1, and its Bernstein coefficients round, so cubic reads get
  // more.
  const bool linear = interpolation == Interpolation::Linear;
  const float magnitude = std::max(std::fabs(vlo), std::fabs(vhi));
  const float slack = linear ? (vlo == vhi ? 0.0f : 4e-7f * magnitude) : 4e-6f * magnitude;
  const float lo_out = linear && vlo >= 0 ? std::max(vlo - slack, 0.0f) : vlo - slack;
  const float hi_out = linear && vhi <= 0 ? std::min(vhi + slack, 0.0f) : vhi + slack;
  return {lo_out, hi_out};
}

}  // namespace felt
