// Coarse-to-fine interval classification of a domain's bricks.
#include "grid/brick_plan.h"

#include <algorithm>

#include "field/eval_interval.h"
#include "util/memory_limit.h"
#include "util/parallel.h"

namespace felt {

namespace {

constexpr int64_t kTop = 16;  // bricks along the side of a group planned at once (128 cells)

struct Planner {
  const Domain& domain;
  int nc;
  ValueClamp clamp;
  BrickPlan& plan;

  // The box holding the centres of cells [lo, hi] (inclusive), a little enlarged: the
  // centres cachewrite computes round on their own, and a bound over a larger box still
  // holds them.
  void box_of(const int64_t lo[3], const int64_t hi[3], Interval out[3]) const {
    Vec3 a(INFINITY), b(-INFINITY);
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 p = domain.index_to_world(Vec3(float(corner & 1 ? hi[0] : lo[0]), float(corner & 2 ? hi[1] : lo[1]),
                                                float(corner & 4 ? hi[2] : lo[2])));
      for (int i = 0; i < 3; ++i) a[i] = std::min(a[i], p[i]), b[i] = std::max(b[i], p[i]);
    }
    const Vec3 h = domain.cell_size();
    const float pad = 1e-3f * std::min({h.x, h.y, h.z});
    for (int i = 0; i < 3; ++i)
      out[i] = Interval(a[i] - pad - 1e-6f * std::fabs(a[i]), b[i] + pad + 1e-6f * std::fabs(b[i]));
  }

  // The value every component holds over a box, if its bounds say so.
  bool decided(const Bound* r, float* value) const {
    for (int c = 0; c < nc; ++c) {
      if (r[c].nan) return false;
      if (r[c].v.lo == r[c].v.hi) value[c] = clamp.apply(r[c].v.lo);
      else if (r[c].v.hi <= clamp.lowest) value[c] = clamp.lowest;
      else if (r[c].v.lo >= clamp.highest) value[c] = clamp.highest;
      else return false;
    }
    return true;
  }

  // Classifies the group of `size` bricks per side at brick (bi, bj, bk).
  void classify(IntervalEvaluator& iv, int64_t bi, int64_t bj, int64_t bk, int64_t size) {
    const int64_t b0[3] = {bi, bj, bk}, nb[3] = {plan.bx, plan.by, plan.bz};
    const int64_t n[3] = {domain.cells()[0], domain.cells()[1], domain.cells()[2]};
    int64_t lo[3], hi[3], bhi[3];
    for (int a = 0; a < 3; ++a) {
      if (b0[a] >= nb[a]) return;
      bhi[a] = std::min(b0[a] + size, nb[a]);
      lo[a] = b0[a] * BrickPlan::kSide;
      hi[a] = std::min(bhi[a] * BrickPlan::kSide, n[a]) - 1;
    }
    Interval box[3];
    box_of(lo, hi, box);
    Bound r[3];
    iv.eval(box[0], box[1], box[2], r);
    float value[3];
    if (decided(r, value)) {
      for (int64_t k = bk; k < bhi[2]; ++k)
        for (int64_t j = bj; j < bhi[1]; ++j)
          for (int64_t i = bi; i < bhi[0]; ++i) {
            const size_t b = size_t((k * plan.by + j) * plan.bx + i);
            for (int c = 0; c < nc; ++c) plan.constant[b * size_t(nc) + size_t(c)] = value[c];
          }
      return;
    }
    if (size == 1) {
      plan.evaluate[size_t((bk * plan.by + bj) * plan.bx + bi)] = 1;
      return;
    }
    const int64_t half = size / 2;
    for (int d = 0; d < 8; ++d)
      classify(iv, bi + (d & 1 ? half : 0), bj + (d & 2 ? half : 0), bk + (d & 4 ? half : 0), half);
  }
};

}  // namespace

BrickPlan plan_bricks(const Tape& program, const Domain& domain, int components, const ValueClamp& clamp) {
  BrickPlan plan;
  plan.components = components;
  plan.bx = (domain.cells()[0] + BrickPlan::kSide - 1) / BrickPlan::kSide;
  plan.by = (domain.cells()[1] + BrickPlan::kSide - 1) / BrickPlan::kSide;
  plan.bz = (domain.cells()[2] + BrickPlan::kSide - 1) / BrickPlan::kSide;
  const double bricks = double(plan.bx) * double(plan.by) * double(plan.bz);
  check_allocation(bricks * (1 + 4.0 * components), "the brick plan of a cache over " + domain.describe());
  plan.evaluate.assign(size_t(bricks), 0);
  plan.constant.assign(size_t(bricks) * size_t(components), 0.0f);
  // The top groups in parallel; each writes only its own bricks.
  const int64_t tx = (plan.bx + kTop - 1) / kTop, ty = (plan.by + kTop - 1) / kTop, tz = (plan.bz + kTop - 1) / kTop;
  Planner planner{domain, components, clamp, plan};
  PerThread<std::unique_ptr<IntervalEvaluator>> evaluators(
      [&] { return std::make_unique<IntervalEvaluator>(program); });
  for_each_batch(tx * ty * tz, 1, evaluators, [&](std::unique_ptr<IntervalEvaluator>& iv, int64_t begin, int64_t) {
    planner.classify(*iv, (begin % tx) * kTop, ((begin / tx) % ty) * kTop, (begin / (tx * ty)) * kTop, kTop);
  });
  for (const uint8_t e : plan.evaluate) plan.evaluated += e;
  return plan;
}

}  // namespace felt
