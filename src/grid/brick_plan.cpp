// A domain's bricks, classified coarse to fine by their regions' bounds.
#include "grid/brick_plan.h"

#include "field/region_bounds.h"
#include "util/memory_limit.h"

namespace felt {

namespace {

// The value every component holds over a region, if its bounds say so.
bool decided(const Bound* r, int components, const ValueClamp& clamp, float* value) {
  for (int c = 0; c < components; ++c) {
    if (r[c].nan) return false;
    if (is_constant(r[c])) value[c] = clamp.apply(r[c].v.lo);
    else if (r[c].v.hi <= clamp.lowest) value[c] = clamp.lowest;
    else if (r[c].v.lo >= clamp.highest) value[c] = clamp.highest;
    else return false;
  }
  return true;
}

}  // namespace

BrickPlan plan_bricks(const Tape& program, const Domain& domain, int components, const ValueClamp& clamp) {
  // Cells along the side of a group planned at once: 4 bricks, so that a 128^3 cache
  // has 64 groups to share among the cores.
  constexpr int64_t kTop = 4 * BrickPlan::kSide;
  BrickPlan plan;
  plan.components = components;
  plan.bx = (domain.cells()[0] + BrickPlan::kSide - 1) / BrickPlan::kSide;
  plan.by = (domain.cells()[1] + BrickPlan::kSide - 1) / BrickPlan::kSide;
  plan.bz = (domain.cells()[2] + BrickPlan::kSide - 1) / BrickPlan::kSide;
  const double bricks = double(plan.bx) * double(plan.by) * double(plan.bz);
  check_allocation(bricks * (1 + 4.0 * components), "the brick plan of a cache over " + domain.describe());
  plan.evaluate.assign(size_t(bricks), 0);
  plan.constant.assign(size_t(bricks) * size_t(components), 0.0f);
  // Regions of whole bricks, coarse to fine; each writes only its own bricks.
  const RegionBounds regions(program, domain, Sites::CellCentres);
  if (pruning_enabled()) plan.pruned = std::make_shared<PrunedTapes>();
  plan.tape.assign(size_t(bricks), nullptr);
  regions.subdivide(
      kTop, BrickPlan::kSide,
      [&](const RegionBounds::Region& region) {
        const CellRange& r = region.cells;
        const Bound* b = region.bounds;
        int64_t lo[3], hi[3];
        for (int a = 0; a < 3; ++a)
          lo[a] = r.lo[size_t(a)] / BrickPlan::kSide,
          hi[a] = (r.hi[size_t(a)] + BrickPlan::kSide - 1) / BrickPlan::kSide;
        float value[3];
        const bool constant = decided(b, components, clamp, value);
        if (!constant && (hi[0] - lo[0] > 1 || hi[1] - lo[1] > 1 || hi[2] - lo[2] > 1))
          return RegionBounds::Next::Split;
        for (int64_t k = lo[2]; k < hi[2]; ++k)
          for (int64_t j = lo[1]; j < hi[1]; ++j)
            for (int64_t i = lo[0]; i < hi[0]; ++i) {
              const size_t brick = size_t((k * plan.by + j) * plan.bx + i);
              if (!constant) {
                plan.evaluate[brick] = 1;
                plan.tape[brick] = region.tape() == &program ? nullptr : region.tape();
              } else {
                for (int c = 0; c < components; ++c) plan.constant[brick * size_t(components) + size_t(c)] = value[c];
              }
            }
        return RegionBounds::Next::Done;
      },
      plan.pruned.get());
  for (const uint8_t e : plan.evaluate) plan.evaluated += e;
  return plan;
}

}  // namespace felt
