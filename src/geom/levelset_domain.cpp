// Octree refinement of a level set's interval bounds to the box of its inside.
#include "geom/levelset_domain.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <unordered_set>
#include <vector>

#include "field/node.h"
#include "field/region_bounds.h"
#include "field/tape.h"
#include "grid/grid_leaf.h"
#include "util/error.h"

namespace felt {

namespace {

constexpr float kReach = 1e4f;          // searched within [-kReach, kReach]^3
constexpr int kSpanCells = 64;          // refine until a box is this fraction of the span
constexpr size_t kMostBoxes = 1 << 18;  // then stop refining: the span is already tight
constexpr int kDefaultCells = 128;      // cells along the longest side without caches

// The finest of the caches a field reads (null if none), by its smallest cell side.
const Domain* finest_cache(const Field& f) {
  const Domain* finest = nullptr;
  float cell = INFINITY;
  std::unordered_set<const Node*> seen;
  std::vector<const Node*> stack{f.node().get()};
  while (!stack.empty()) {
    const Node* n = stack.back();
    stack.pop_back();
    if (!seen.insert(n).second) continue;
    if (n->op() == FieldOp::Leaf)
      if (const auto* g = dynamic_cast<const GridLeaf*>(n->payload().leaf.get())) {
        const Vec3 h = g->grid()->domain().cell_size();
        if (std::min({h.x, h.y, h.z}) < cell) {
          cell = std::min({h.x, h.y, h.z});
          finest = &g->grid()->domain();
        }
      }
    for (const NodeRef& c : n->children()) stack.push_back(c.get());
  }
  return finest;
}

}  // namespace

Domain levelset_domain(const Field& levelset) {
  if (!levelset.valid() || levelset.type() != FieldType::Scalar) throw Error("ls2shape needs a scalarfield level set");
  const Tape tape = compile({levelset});
  // Regions of a lattice of 2^29 cells a side (a domain's most) over the searched cube,
  // breadth first: boxes down to 4e-5 wide.
  constexpr int kLevels = 29;
  constexpr int64_t kSide = int64_t(1) << kLevels;
  const RegionBounds regions(tape,
                             Domain::with_cells(Vec3(-kReach), Vec3(2 * kReach), Vec3(0, 0, 0), {kSide, kSide, kSide}),
                             Sites::WholeCells);
  const auto ev = make_box_evaluator(tape);
  std::vector<CellRange> boxes{regions.all()};
  Vec3 lo, hi;
  for (int level = 0;; ++level) {
    // Keep the boxes where the level set may be >= 0 (or NaN: no bound says otherwise).
    std::vector<CellRange> kept;
    lo = Vec3(INFINITY), hi = Vec3(-INFINITY);
    bool at_edge = false;
    for (const CellRange& r : boxes) {
      Bound b;
      regions.bound(*ev, r, &b);
      if (!b.nan && b.v.hi < 0) continue;
      kept.push_back(r);
      const WorldBox w = regions.box(r);
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], w.lo[a]);
        hi[a] = std::max(hi[a], w.hi[a]);
        at_edge |= r.lo[size_t(a)] == 0 || r.hi[size_t(a)] == kSide;
      }
    }
    if (kept.empty()) throw Error("ls2shape: the level set is negative everywhere: it has no inside to mesh");
    const float span = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    const int64_t size = kept.front().extent(0);
    if (float(double(size) * 2 * kReach / double(kSide)) * kSpanCells <= span || kept.size() * 8 > kMostBoxes ||
        level == kLevels) {
      if (at_edge)
        throw Error("ls2shape: cannot tell where the level set's inside ends: it may reach 10000 from the origin, as "
                    "a plane's does, or a cache's whose background is not negative; give ls2shape a domain");
      break;
    }
    boxes.clear();
    for (const CellRange& r : kept) {
      const int64_t h = r.extent(0) / 2;
      for (int c = 0; c < 8; ++c) {
        CellRange child;
        for (int a = 0; a < 3; ++a) {
          child.lo[size_t(a)] = r.lo[size_t(a)] + ((c >> a) & 1 ? h : 0);
          child.hi[size_t(a)] = child.lo[size_t(a)] + h;
        }
        boxes.push_back(child);
      }
    }
  }
  const Domain* cache = finest_cache(levelset);
  if (cache && cache->orientation() == Vec3(0, 0, 0)) {
    // On the cache's own lattice, so its samples are the cache's values, two cells out.
    const Vec3 h = cache->cell_size(), o = cache->origin();
    Vec3 first;
    std::array<int64_t, 3> cells{};
    for (int a = 0; a < 3; ++a) {
      const double i0 = std::floor((double(lo[a]) - o[a]) / h[a]) - 2,
                   i1 = std::ceil((double(hi[a]) - o[a]) / h[a]) + 2;
      first[a] = float(o[a] + i0 * h[a]);
      cells[size_t(a)] = int64_t(i1 - i0);
    }
    return Domain::with_cells(first, Vec3(float(cells[0]) * h.x, float(cells[1]) * h.y, float(cells[2]) * h.z),
                              Vec3(0, 0, 0), cells);
  }
  float cell = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}) / kDefaultCells;
  if (cache) cell = std::min({cache->cell_size().x, cache->cell_size().y, cache->cell_size().z});
  const Vec3 pad(2 * cell);
  return Domain(lo - pad, hi - lo + 2 * pad, Vec3(0, 0, 0), Vec3(cell));
}

}  // namespace felt
