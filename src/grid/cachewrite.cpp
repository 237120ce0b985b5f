// cachewrite: sampling a field into a dense or sparse grid, brick by brick, where its
// bounds leave the values undecided.
#include <algorithm>
#include <vector>

#include "field/eval_batch.h"
#include "grid/cache.h"
#include "grid/grid_leaf.h"
#include "util/error.h"
#include "util/memory_limit.h"
#include "util/parallel.h"
#include "util/progress.h"

namespace felt {

namespace {

constexpr int64_t kSide = BrickPlan::kSide;
constexpr int64_t kBlock = SparseBricks::kCells;
constexpr int64_t kLanes = int64_t(BatchEvaluator::kLanes);

const char* kind_name(int components) {
  return components == 1 ? "scalarcache" : (components == 3 ? "vectorcache" : "matrixcache");
}

// Evaluates the program at the cells of the listed bricks, each with its plan's tape (the
// program or one pruned for the brick's region), on all cores, writing each row of a
// brick's cells, clamped, at row_at(i, j, k): where cell (i, j, k)'s components start,
// the row's cells following it contiguously (x fastest, as dense grids and sparse
// blocks both lay them out).
template <class RowAt>
void evaluate_bricks(const Tape& program, const BrickPlan& plan, const Domain& domain, int nc, const ValueClamp& clamp,
                     const std::vector<int64_t>& bricks, RowAt&& row_at) {
  // Per thread: the evaluators of the bricks' pruned tapes, and of the full program
  // (told how much work it has, so that a long one may be compiled).
  struct Evaluators {
    PointEvaluators pruned;
    std::unique_ptr<PointEvaluator> full;
  };
  PerThread<Evaluators> evaluators;
  const double points = double(bricks.size()) * double(kSide * kSide * kSide);
  Progress progress("cachewrite", int64_t(bricks.size()));
  const int64_t n[3] = {domain.cells()[0], domain.cells()[1], domain.cells()[2]};
  const int64_t bx = plan.bx, by = plan.by;
  for_each_batch(
      int64_t(bricks.size()), 1, evaluators,
      [&](Evaluators& evs, int64_t begin, int64_t) {
        const int64_t b = bricks[size_t(begin)];
        const Tape* tape = plan.tape[size_t(b)];
        if (!tape && !evs.full) evs.full = make_point_evaluator(program, points);
        PointEvaluator* ev = tape ? &evs.pruned.of(*tape) : evs.full.get();
        const int64_t i0 = (b % bx) * kSide, j0 = ((b / bx) % by) * kSide, k0 = (b / (bx * by)) * kSide;
        const int64_t mx = std::min(kSide, n[0] - i0), my = std::min(kSide, n[1] - j0), mz = std::min(kSide, n[2] - k0);
        float xs[kBlock], ys[kBlock], zs[kBlock], vals[3][kBlock];
        const int64_t m = mx * my * mz;
        for (int64_t k = 0, row = 0; k < mz; ++k)
          for (int64_t j = 0; j < my; ++j, row += mx)
            domain.cell_centres(i0, mx, j0 + j, k0 + k, xs + row, ys + row, zs + row);
        for (int64_t q = 0; q < m; q += kLanes) {
          float* outs[3] = {vals[0] + q, vals[1] + q, vals[2] + q};
          ev->eval(xs + q, ys + q, zs + q, size_t(std::min(kLanes, m - q)), outs);
        }
        if (clamp.clamps())
          for (int c = 0; c < nc; ++c)
            for (int64_t q = 0; q < m; ++q) vals[c][q] = clamp.apply(vals[c][q]);
        for (int64_t k = 0, row = 0; k < mz; ++k)
          for (int64_t j = 0; j < my; ++j, row += mx) {
            float* to = row_at(i0, j0 + j, k0 + k);
            for (int c = 0; c < nc; ++c)
              for (int64_t q = 0; q < mx; ++q) to[q * nc + c] = vals[c][row + q];
          }
      },
      &progress);
}

bool fits_dense(const Domain& domain, int nc) {
  return double(domain.cell_count()) * nc * sizeof(float) <= double(memory_limit_bytes());
}

}  // namespace

bool stores_sparse(Storage storage, int64_t stored_bricks, const Domain& domain, int components) {
  if (storage != Storage::Auto) return storage == Storage::Sparse;
  const double bricks = double((domain.cells()[0] + kSide - 1) / kSide) *
                        double((domain.cells()[1] + kSide - 1) / kSide) *
                        double((domain.cells()[2] + kSide - 1) / kSide);
  const double share = double(stored_bricks) / bricks;
  const double dense_bytes = double(domain.cell_count()) * components * sizeof(float);
  return share <= 0.25 || (share <= 0.5 && dense_bytes > double(1 << 30)) || !fits_dense(domain, components);
}

GridRef sample_to_grid(const Field& f, const Domain& domain, Vec3 background, Outside outside,
                       const GridOptions& options) {
  if (!f.valid()) throw Error("cachewrite: undefined field");
  if (f.type() == FieldType::Matrix)
    throw Error("cachewrite: matrix fields cannot be cached yet; cache their rows as vectorfields");
  const int nc = component_count(f.type());
  const ValueClamp clamp = nc == 1 ? options.clamp : ValueClamp{};
  // A field that is a grid on these very cells, with this background: its samples are
  // its values, so the grid itself (immutable, shared) is the result. Caching
  // fftdivfree's periodic velocity for a file then keeps it exactly, tiling included; a
  // cache that asks for an outside, a clamp or a storage of its own says so.
  if (const GridRef* same = grid_on_cells(f, domain);
      same && (*same)->background_vector() == background && !clamp.clamps() &&
      (outside == Outside::Background || (*same)->outside() == outside) &&
      (options.storage == Storage::Auto || (options.storage == Storage::Sparse) == (*same)->sparse()))
    return *same;

  const Tape program = compile({f});
  const BrickPlan plan = plan_bricks(program, domain, nc, clamp);
  std::vector<int64_t> evaluated;
  evaluated.reserve(size_t(plan.evaluated));
  for (int64_t b = 0; b < plan.bricks(); ++b)
    if (plan.evaluate[size_t(b)]) evaluated.push_back(b);

  const bool sparse = stores_sparse(options.storage, plan.evaluated, domain, nc);

  if (!sparse) {
    auto grid = std::make_shared<GridData>(domain, nc, background, GridData::Unset{});  // every cell is written below
    float* out = grid->mutable_data();
    const int64_t nx = domain.cells()[0], ny = domain.cells()[1], nz = domain.cells()[2];
    for (int64_t b = 0; b < plan.bricks(); ++b) {  // the decided bricks hold their values
      if (plan.evaluate[size_t(b)]) continue;
      const int64_t i0 = (b % plan.bx) * kSide, j0 = ((b / plan.bx) % plan.by) * kSide,
                    k0 = (b / (plan.bx * plan.by)) * kSide;
      const float* v = &plan.constant[size_t(b) * size_t(nc)];
      for (int64_t k = k0; k < std::min(k0 + kSide, nz); ++k)
        for (int64_t j = j0; j < std::min(j0 + kSide, ny); ++j)
          for (int64_t i = i0; i < std::min(i0 + kSide, nx); ++i)
            for (int c = 0; c < nc; ++c) out[grid->offset(i, j, k) + size_t(c)] = v[c];
    }
    evaluate_bricks(program, plan, domain, nc, clamp, evaluated,
                    [&](int64_t i, int64_t j, int64_t k) { return out + grid->offset(i, j, k); });
    grid->set_outside(outside);
    return grid;
  }

  SparseBricks s = SparseBricks::over(domain);
  s.table.assign(size_t(plan.bricks()), 0);
  ConstantBlocks constants(nc);
  for (int64_t b = 0; b < plan.bricks(); ++b)
    if (!plan.evaluate[size_t(b)]) s.table[size_t(b)] = constants.block_of(&plan.constant[size_t(b) * size_t(nc)]);
  s.allocate(constants, evaluated.size(), nc, std::string("a sparse ") + kind_name(nc) + " over " + domain.describe());
  for (size_t e = 0; e < evaluated.size(); ++e) s.table[size_t(evaluated[e])] = s.constant_blocks + uint32_t(e);
  // Cells of a partial brick beyond the domain are never read; they are set all the same.
  for (size_t e = 0; e < evaluated.size(); ++e) {
    float* block = s.pool.get() + (size_t(s.constant_blocks) + e) * size_t(kBlock) * size_t(nc);
    for (int64_t q = 0; q < kBlock; ++q)
      for (int c = 0; c < nc; ++c) block[size_t(q) * size_t(nc) + size_t(c)] = nc == 1 ? background.x : background[c];
  }
  float* pool = s.pool.get();
  const uint32_t* table = s.table.data();
  const int64_t bx = s.bx, by = s.by;
  evaluate_bricks(program, plan, domain, nc, clamp, evaluated, [&](int64_t i, int64_t j, int64_t k) {
    const size_t brick = size_t(((k >> 3) * by + (j >> 3)) * bx + (i >> 3));
    return pool + (size_t(table[brick]) * size_t(kBlock) + SparseBricks::in_brick(i, j, k)) * size_t(nc);
  });
  auto grid = std::make_shared<GridData>(domain, nc, background, std::move(s));
  grid->set_outside(outside);
  return grid;
}

GridRef background_grid(const Domain& domain, int components, Vec3 background, Outside outside, Storage storage) {
  std::shared_ptr<GridData> grid;
  if (storage == Storage::Dense) {
    grid = std::make_shared<GridData>(domain, components, background);
  } else {
    SparseBricks s = SparseBricks::over(domain);
    ConstantBlocks constants(components);
    constants.block_of(&background.x);
    s.allocate(constants, 0, components,
               std::string("a sparse ") + kind_name(components) + " over " + domain.describe());
    s.table.assign(size_t(s.bx * s.by * s.bz), 0);
    grid = std::make_shared<GridData>(domain, components, background, std::move(s));
  }
  grid->set_outside(outside);
  return grid;
}

GridRef densified(const GridRef& grid) {
  if (!grid->sparse()) return grid;
  auto dense =
      std::make_shared<GridData>(grid->domain(), grid->components(), grid->background_vector(), GridData::Unset{});
  float* out = dense->mutable_data();
  const size_t nc = size_t(grid->components());
  for (int64_t k = 0; k < grid->nz(); ++k)
    for (int64_t j = 0; j < grid->ny(); ++j)
      for (int64_t i = 0; i < grid->nx(); ++i)
        std::memcpy(out + dense->offset(i, j, k), grid->cell(i, j, k), nc * sizeof(float));
  dense->set_outside(grid->outside());
  return dense;
}

}  // namespace felt
