// Bounds of a compiled program over regions of space, coarse to fine: the one place that
// turns ranges of a lattice's cells into world boxes and bounds every output over them
// (docs/engine.md#regions-of-space). Cachewrite's brick plan, the renderer's zones (its
// empty space, its constant regions, and the majorants a path tracer needs), knife
// cuts, ls2shape's search and upperbound/lowerbound all go through it.
//
// The padding rule, once: a region's world box is the hull of the exact image of its
// local box, widened on axis i by 2^-20 (|o_i| + sum_j |R_ij| m_j), where o is the
// lattice's origin, R its rotation and m_j the largest magnitude of the region's local
// coordinate j. A float computation of a point from a local position (index * cell size,
// rotated, translated: to_world, index_to_world, cell_center) makes at most 8 roundings
// per coordinate, each within 2^-24 of the magnitudes above, so its result lies within
// 2^-21 (...) of the exact image, inside the box with a factor 2 to spare. A point a
// consumer computes otherwise (a ray sample) is checked against the box itself
// (WorldBox::contains, exact float comparisons) before a region's bound is used for it.
#pragma once

#include <array>
#include <cstdint>
#include <functional>

#include "field/evaluator.h"
#include "field/prune.h"
#include "field/tape.h"
#include "math/domain.h"
#include "math/interval.h"

namespace felt {

// Cells [lo, hi) of a lattice along each axis.
struct CellRange {
  std::array<int64_t, 3> lo{}, hi{};
  int64_t extent(int a) const { return hi[size_t(a)] - lo[size_t(a)]; }
  int64_t count() const { return extent(0) * extent(1) * extent(2); }
  bool single() const { return extent(0) == 1 && extent(1) == 1 && extent(2) == 1; }
};

struct WorldBox {
  Vec3 lo, hi;
  bool contains(const Vec3& p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
};

// Which points of its cells a region stands for: the cells' centres (where caches sample
// and knife cuts test) or the whole cells (where rays march).
enum class Sites { CellCentres, WholeCells };

// What a region's bound decides for a scalar output: one value (lo == hi, no NaN) or
// nothing. Every consumer that skips evaluation where a bound is one value asks this.
inline bool is_constant(const Bound& b) { return !b.nan && b.v.lo == b.v.hi; }

class RegionBounds {
 public:
  // Regions are cell ranges of `lattice` (its cells need not be any cache's).
  RegionBounds(const Tape& program, const Domain& lattice, Sites sites);

  const Domain& lattice() const { return lattice_; }
  const Tape& program() const { return *program_; }
  CellRange all() const { return {{0, 0, 0}, lattice_.cells()}; }

  // The padded world box of the region's sites (the rule above).
  WorldBox box(const CellRange& r) const;
  // out[k] bounds output k at every point of box(r); `ev` is the calling thread's.
  void bound(BoxEvaluator& ev, const CellRange& r, Bound* out) const;
  // The same over a whole world box (upperbound of a domain's hull, all space).
  static void bound(BoxEvaluator& ev, const WorldBox& box, Bound* out);

  // What a visit sees of a region.
  class Region {
   public:
    CellRange cells;
    const Bound* bounds;  // one per output
    // The tape for the region's points: program(), or with pruning one specialised to
    // the region (field/prune.h: the same bits at every point of box(cells)). Built on
    // first demand: regions their bounds decide never need one.
    const Tape* tape() const {
      if (!own_) own_ = pruned_ ? pruned_->specialise(from_, *choices_) : from_;
      return own_;
    }

   private:
    friend class RegionBounds;
    Region(const CellRange& c, const Bound* b, const Tape* from, PrunedTapes* pruned,
           const std::vector<Choice>* choices)
        : cells(c), bounds(b), from_(from), pruned_(pruned), choices_(choices) {}
    const Tape* from_;
    PrunedTapes* pruned_;
    const std::vector<Choice>* choices_;
    mutable const Tape* own_ = nullptr;
  };
  // What a visit asks for a region after seeing its bounds.
  enum class Next { Done, Split, StopAll };
  // Visits the lattice coarse to fine: blocks of `top` cells a side (a multiple of
  // `unit`), in parallel, each depth first on one thread and split into octants (every
  // axis longer than `unit` cells halved at a multiple of `unit`) while `visit(region,
  // bounds)` answers Split; a region of at most `unit` cells a side is never split.
  // StopAll ends the search (knife cuts stop at the first inside they find). `visit` runs
  // on many threads at once and must write only what its region owns. The regions, and
  // so the results, are the same for any thread count. With `pruned`, each region's
  // bounds come from its parent's tape, and its tape is that one pruned by the choices
  // its bounds decide (so tapes shrink as regions do).
  void subdivide(int64_t top, int64_t unit, const std::function<Next(const Region&)>& visit,
                 PrunedTapes* pruned = nullptr) const;

 private:
  const Tape* program_;
  Domain lattice_;
  Sites sites_;
};

// A world box (exact hull of a domain's box, then the rule's padding).
WorldBox padded_hull(const Domain& domain);

}  // namespace felt
