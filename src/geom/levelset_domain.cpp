// Octree refinement of a level set's interval bounds to the box of its inside.
#include "geom/levelset_domain.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <unordered_set>
#include <vector>

#include "field/eval_interval.h"
#include "field/node.h"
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

struct Box {
  Vec3 lo;
  float size;
};

}  // namespace

Domain levelset_domain(const Field& levelset) {
  if (!levelset.valid() || levelset.type() != FieldType::Scalar) throw Error("ls2shape needs a scalarfield level set");
  const Tape tape = compile({levelset});
  IntervalEvaluator iv(tape);
  std::vector<Box> boxes{{Vec3(-kReach), 2 * kReach}};
  Vec3 lo, hi;
  for (int level = 0;; ++level) {
    // Keep the boxes where the level set may be >= 0 (or NaN: no bound says otherwise).
    std::vector<Box> kept;
    lo = Vec3(INFINITY), hi = Vec3(-INFINITY);
    for (const Box& b : boxes) {
      Bound r;
      iv.eval(Interval(b.lo.x, b.lo.x + b.size), Interval(b.lo.y, b.lo.y + b.size), Interval(b.lo.z, b.lo.z + b.size),
              &r);
      if (!r.nan && r.v.hi < 0) continue;
      kept.push_back(b);
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], b.lo[a]);
        hi[a] = std::max(hi[a], b.lo[a] + b.size);
      }
    }
    if (kept.empty()) throw Error("ls2shape: the level set is negative everywhere: it has no inside to mesh");
    const float span = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    if (kept.front().size * kSpanCells <= span || kept.size() * 8 > kMostBoxes || level > 40) {
      if (lo.x <= -kReach || lo.y <= -kReach || lo.z <= -kReach || hi.x >= kReach || hi.y >= kReach || hi.z >= kReach)
        throw Error("ls2shape: cannot tell where the level set's inside ends: it may reach 10000 from the origin, as "
                    "a plane's does, or a cache's whose background is not negative; give ls2shape a domain");
      break;
    }
    boxes.clear();
    for (const Box& b : kept) {
      const float h = b.size / 2;
      for (int c = 0; c < 8; ++c) boxes.push_back({b.lo + Vec3(c & 1 ? h : 0, c & 2 ? h : 0, c & 4 ? h : 0), h});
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
