// Padded region boxes and the coarse-to-fine subdivision over them.
#include "field/region_bounds.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <vector>

#include "util/parallel.h"

namespace felt {

namespace {

// The rule's relative widening, 2^-20: twice the error of 8 roundings of 2^-24.
constexpr double kPadding = 1.0 / (1 << 20);

// The hull of the exact image of the local box [a, b] under world = o + R local, in
// double, rounded outward to float after the rule's padding.
WorldBox padded_image(const Domain& d, const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const Mat3& R = d.rotation();
  WorldBox w;
  for (int i = 0; i < 3; ++i) {
    double lo = d.origin()[i], hi = lo, magnitude = std::fabs(double(d.origin()[i]));
    for (int j = 0; j < 3; ++j) {
      const double r = R.m[i][j], u = r * a[size_t(j)], v = r * b[size_t(j)];
      lo += std::min(u, v);
      hi += std::max(u, v);
      magnitude += std::fabs(r) * std::max(std::fabs(a[size_t(j)]), std::fabs(b[size_t(j)]));
    }
    const double pad = kPadding * magnitude + 1e-37;
    w.lo[i] = std::nextafter(float(lo - pad), -INFINITY);
    w.hi[i] = std::nextafter(float(hi + pad), INFINITY);
  }
  return w;
}

}  // namespace

RegionBounds::RegionBounds(const Tape& program, const Domain& lattice, Sites sites)
    : program_(&program), lattice_(lattice), sites_(sites) {}

WorldBox RegionBounds::box(const CellRange& r) const {
  // Cell i spans [i, i + 1] cells of the local box; its centre is i + 1/2.
  const double inset = sites_ == Sites::CellCentres ? 0.5 : 0.0;
  std::array<double, 3> a, b;
  for (int j = 0; j < 3; ++j) {
    const double h = lattice_.cell_size()[j];
    a[size_t(j)] = (double(r.lo[size_t(j)]) + inset) * h;
    b[size_t(j)] = (double(r.hi[size_t(j)]) - inset) * h;
  }
  return padded_image(lattice_, a, b);
}

void RegionBounds::bound(BoxEvaluator& ev, const CellRange& r, Bound* out) const { bound(ev, box(r), out); }

void RegionBounds::bound(BoxEvaluator& ev, const WorldBox& b, Bound* out) {
  ev.eval(Interval(b.lo.x, b.hi.x), Interval(b.lo.y, b.hi.y), Interval(b.lo.z, b.hi.z), out);
}

WorldBox padded_hull(const Domain& d) {
  const Vec3 L = d.lengths();
  return padded_image(d, {0, 0, 0}, {double(L.x), double(L.y), double(L.z)});
}

void RegionBounds::subdivide(int64_t top, int64_t unit, const std::function<Next(const Region&)>& visit,
                             PrunedTapes* pruned) const {
  top = std::max(unit, top / unit * unit);
  std::atomic<bool> stopped{false};
  const size_t outputs = std::max<size_t>(program_->output_count(), 1);
  struct Level {
    std::vector<Bound> bounds;
    std::vector<Choice> choices;
  };
  struct State {
    BoxEvaluators evaluators;
    std::vector<Level> levels;  // depth first: one per depth
  };
  PerThread<State> states;
  struct Part {
    CellRange cells;
    const Tape* tape;  // its parent's: what its bounds are computed from
  };
  // Bounds r on `tape` and visits it: the tape r's parts start from where it is split
  // (with pruning, that one pruned by r's choices), else null.
  auto examine = [&](State& s, const CellRange& r, const Tape* tape, size_t depth) -> const Tape* {
    if (stopped.load(std::memory_order_relaxed)) return nullptr;
    if (s.levels.size() <= depth) s.levels.resize(depth + 1);
    Level& level = s.levels[depth];
    level.bounds.resize(outputs);
    const WorldBox b = box(r);
    BoxEvaluator& ev = s.evaluators.of(*tape);
    Choice* choices = nullptr;
    if (pruned) {
      level.choices.resize(tape->code.size());
      choices = level.choices.data();
    }
    ev.eval(Interval(b.lo.x, b.hi.x), Interval(b.lo.y, b.hi.y), Interval(b.lo.z, b.hi.z), level.bounds.data(), choices);
    const Region region(r, level.bounds.data(), tape, pruned, &level.choices);
    const Next next = visit(region);
    if (next == Next::StopAll) stopped.store(true, std::memory_order_relaxed);
    return next == Next::Split ? region.tape() : nullptr;
  };
  // r's parts: every axis longer than a unit halved, at a multiple of the unit.
  auto parts_of = [unit](const CellRange& r, auto&& each) {
    int64_t mid[3];
    bool splits[3];
    for (int a = 0; a < 3; ++a) {
      const int64_t units = (r.extent(a) + unit - 1) / unit;
      splits[a] = units > 1;
      mid[a] = r.lo[size_t(a)] + (units + 1) / 2 * unit;
    }
    if (!splits[0] && !splits[1] && !splits[2]) return;
    for (int c = 0; c < 8; ++c) {
      CellRange part = r;
      bool exists = true;
      for (int a = 0; a < 3; ++a) {
        if (!((c >> a) & 1)) {
          if (splits[a]) part.hi[size_t(a)] = mid[a];
        } else if (splits[a]) {
          part.lo[size_t(a)] = mid[a];
        } else {
          exists = false;
        }
      }
      if (exists) each(part);
    }
  };
  auto descend = [&](auto&& self, State& s, const CellRange& r, const Tape* tape, size_t depth) -> void {
    const Tape* parts_tape = examine(s, r, tape, depth);
    if (parts_tape) parts_of(r, [&](const CellRange& part) { self(self, s, part, parts_tape, depth + 1); });
  };
  auto fits = [top](const CellRange& r) { return r.extent(0) <= top && r.extent(1) <= top && r.extent(2) <= top; };
  // Regions larger than `top` a side, level by level from the whole lattice, each level
  // in parallel: their tapes, pruned once here, start every block below them (starting
  // each block from the full program would prune it once per block).
  std::vector<Part> blocks, level{{all(), program_}};
  while (!level.empty()) {
    std::vector<Part> coarse;
    for (const Part& p : level) (fits(p.cells) ? blocks : coarse).push_back(p);
    std::vector<std::vector<Part>> parts(coarse.size());
    for_each_batch(int64_t(coarse.size()), 1, states, [&](State& s, int64_t q, int64_t) {
      const Part& p = coarse[size_t(q)];
      if (const Tape* t = examine(s, p.cells, p.tape, 0))
        parts_of(p.cells, [&](const CellRange& part) { parts[size_t(q)].push_back({part, t}); });
    });
    level.clear();
    for (const std::vector<Part>& ps : parts) level.insert(level.end(), ps.begin(), ps.end());
  }
  // Then each block depth first, on one thread.
  for_each_batch(int64_t(blocks.size()), 1, states, [&](State& s, int64_t q, int64_t) {
    descend(descend, s, blocks[size_t(q)].cells, blocks[size_t(q)].tape, 0);
  });
}

}  // namespace felt
