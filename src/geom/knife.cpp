// Knife cuts by a pruned tree of sign patterns; mesh components by union-find.
#include "geom/knife.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

#include "field/region_bounds.h"
#include "field/tape.h"
#include "grid/cache.h"
#include "util/error.h"
#include "util/parallel.h"

namespace felt {

namespace {

// Whether a level set is > 0 at some cell centre of a region: regions its bound puts
// wholly <= 0 are dropped, the rest halved down to 4^3 cells, whose centres are tested.
class InsideFinder {
 public:
  InsideFinder(const Field& f, const Domain& region)
      : tape_(compile({f})), regions_(tape_, region, Sites::CellCentres), centres_([&] { return Centres(tape_); }) {}

  bool any() {
    std::atomic<bool> found{false};
    regions_.subdivide(kTop, kUnit, [&](const RegionBounds::Region& region) {
      const CellRange& r = region.cells;
      if (!region.bounds->nan && region.bounds->v.hi <= 0) return RegionBounds::Next::Done;
      if (r.count() > kUnit * kUnit * kUnit) return RegionBounds::Next::Split;
      if (!centres_.local().positive(regions_.lattice(), r)) return RegionBounds::Next::Done;
      found = true;
      return RegionBounds::Next::StopAll;
    });
    return found;
  }

 private:
  static constexpr int64_t kTop = 64, kUnit = 4;

  // A thread's evaluator of the cell centres of a unit region.
  struct Centres {
    explicit Centres(const Tape& t) : ev(make_point_evaluator(t)) {}
    std::unique_ptr<PointEvaluator> ev;
    std::vector<float> x, y, z, values;
    bool positive(const Domain& d, const CellRange& r) {
      x.clear(), y.clear(), z.clear();
      for (int64_t k = r.lo[2]; k < r.hi[2]; ++k)
        for (int64_t j = r.lo[1]; j < r.hi[1]; ++j)
          for (int64_t i = r.lo[0]; i < r.hi[0]; ++i) {
            const Vec3 p = d.cell_center(i, j, k);
            x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
          }
      values.resize(x.size());
      float* out = values.data();
      ev->eval(x.data(), y.data(), z.data(), x.size(), &out);
      return std::any_of(values.begin(), values.end(), [](float v) { return v > 0; });
    }
  };

  Tape tape_;
  RegionBounds regions_;
  PerThread<Centres> centres_;
};

Field cut(const Field& piece, const Field& side, CutForm form) {
  if (form == CutForm::Min) return min(piece, side);
  const Field inside = mask(piece), outside = Field(1.0f) - inside;
  return (outside + inside * side) * piece;
}

}  // namespace

bool has_inside(const Field& levelset, const Domain& region) {
  if (!levelset.valid() || levelset.type() != FieldType::Scalar)
    throw Error("knifecut: level sets must be scalarfields");
  return InsideFinder(levelset, region).any();
}

std::vector<Field> knife_cut(const Field& l0, const std::vector<Field>& knives, const Domain& region, CutForm form,
                             CutStats* stats, bool prune) {
  if (knives.size() > 24) throw Error("knifecut: at most 24 knives (2^24 sign patterns)");
  CutStats local;
  CutStats& s = stats ? *stats : local;
  s = {};
  s.patterns = int64_t(1) << knives.size();
  // Knives that leave little of l0 on one side first: that side's subtree empties early.
  // (8 random blades through a sphere: 243 partial pieces tested, against 261 in the
  // order given and 311 with the most even cuts first.)
  std::vector<size_t> order(knives.size());
  std::iota(order.begin(), order.end(), size_t(0));
  if (prune && knives.size() > 1) {
    const double whole = integrate(mask(l0), region);
    std::vector<double> lopsided(knives.size(), 0.0);
    if (whole > 0)
      for (size_t j = 0; j < knives.size(); ++j)
        lopsided[j] = std::fabs(integrate(mask(min(l0, knives[j])), region) / whole - 0.5);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return lopsided[a] > lopsided[b]; });
  }
  std::vector<Field> pieces;
  // Depth first, + before -: the pieces come out in the order of their patterns.
  auto descend = [&](auto&& self, const Field& piece, size_t j) -> void {
    if (prune) {
      ++s.tested;
      if (!has_inside(piece, region)) return;
    }
    if (j == knives.size()) {
      pieces.push_back(piece);
      return;
    }
    self(self, cut(piece, knives[order[j]], form), j + 1);
    self(self, cut(piece, -knives[order[j]], form), j + 1);
  };
  descend(descend, l0, 0);
  s.pieces = int64_t(pieces.size());
  return pieces;
}

std::vector<Mesh> mesh_components(const Mesh& mesh) {
  std::vector<uint32_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& t : mesh.triangles)
    for (int e = 1; e < 3; ++e) {
      const uint32_t a = root(t[0]), b = root(t[size_t(e)]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  // Components numbered by their smallest vertex, then sorted by size.
  std::vector<int64_t> component(mesh.vertices.size(), -1), local(mesh.vertices.size(), -1);
  std::vector<Mesh> parts;
  for (const auto& t : mesh.triangles) {
    const uint32_t r = root(t[0]);
    if (component[r] < 0) {
      component[r] = int64_t(parts.size());
      parts.emplace_back();
    }
    Mesh& m = parts[size_t(component[r])];
    std::array<uint32_t, 3> tri{};
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = t[size_t(c)];
      if (local[v] < 0) {
        local[v] = int64_t(m.vertices.size());
        m.vertices.push_back(mesh.vertices[v]);
        for (const auto& [name, values] : mesh.attributes) m.attributes[name].push_back(values[v]);
      }
      tri[size_t(c)] = uint32_t(local[v]);
    }
    m.triangles.push_back(tri);
  }
  std::stable_sort(parts.begin(), parts.end(),
                   [](const Mesh& a, const Mesh& b) { return a.triangles.size() > b.triangles.size(); });
  return parts;
}

}  // namespace felt
