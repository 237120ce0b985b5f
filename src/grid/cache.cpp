// Parallel, deterministic sampling of fields into grids.
#include "grid/cache.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "field/eval_batch.h"
#include "grid/cell_centres.h"
#include "grid/grid_leaf.h"
#include "util/error.h"
#include "util/parallel.h"
#include "util/progress.h"

namespace felt {

namespace {

void check_cacheable(FieldType t, const char* what) {
  if (t == FieldType::Matrix)
    throw Error(std::string(what) + ": matrix fields cannot be cached yet; cache their rows as vectorfields");
}

constexpr int64_t kBatch = int64_t(BatchEvaluator::kLanes);

// Evaluates `f` at every cell centre of `domain` in fixed batches of kBatch cells on all
// cores, handing each batch to consume(first cell, count, values of each component).
template <class Consume>
void evaluate_cells(const Field& f, const Domain& domain, Progress* progress, Consume&& consume) {
  const Tape prog = compile({f});
  PerThread<std::unique_ptr<PointEvaluator>> evaluators(
      [&] { return make_point_evaluator(prog, double(domain.cell_count())); });
  for_each_batch(
      domain.cell_count(), kBatch, evaluators,
      [&](std::unique_ptr<PointEvaluator>& ev, int64_t begin, int64_t end) {
        eval_cell_centres(*ev, domain, begin, end - begin,
                          [&](int64_t first, int64_t m, float* const* vals, const float*, const float*, const float*) {
                            consume(first, m, vals);
                          });
      },
      progress);
}

}  // namespace

double integrate(const Field& f, const Domain& domain) {
  if (!f.valid() || f.type() != FieldType::Scalar) throw Error("integral: the field must be a scalarfield");
  std::vector<double> partial(size_t((domain.cell_count() + kBatch - 1) / kBatch), 0.0);
  evaluate_cells(f, domain, nullptr, [&](int64_t begin, int64_t m, float* const* vals) {
    double sum = 0;
    for (int64_t q = 0; q < m; ++q) sum += double(vals[0][q]);
    partial[size_t(begin / kBatch)] = sum;
  });
  double sum = 0;  // in batch order: the same bits on any thread count
  for (double s : partial) sum += s;
  const Vec3 h = domain.cell_size();
  return sum * double(h.x) * double(h.y) * double(h.z);
}

double maximum_over_cells(const Field& f, const Domain& domain) {
  if (!f.valid() || f.type() != FieldType::Scalar) throw Error("maximum: the field must be a scalarfield");
  std::vector<float> partial(size_t((domain.cell_count() + kBatch - 1) / kBatch), 0.0f);
  evaluate_cells(f, domain, nullptr, [&](int64_t begin, int64_t m, float* const* vals) {
    float most = vals[0][0];
    for (int64_t q = 0; q < m; ++q)
      most = std::isnan(vals[0][q]) || std::isnan(most) ? NAN : std::max(most, vals[0][q]);
    partial[size_t(begin / kBatch)] = most;
  });
  float most = partial[0];
  for (float v : partial) most = std::isnan(v) || std::isnan(most) ? NAN : std::max(most, v);
  return most;
}

Field grid_field(const GridRef& grid, Interpolation interpolation) {
  FELT_ASSERT(grid != nullptr);
  if (grid->components() != 1 && grid->components() != 3)
    throw Error("only scalar and vector caches can be read as fields");
  return leaf_field(std::make_shared<const GridLeaf>(grid, interpolation));
}

Cache::Cache(const Domain& domain, FieldType type, Vec3 background, Outside outside, const GridOptions& options)
    : domain_(domain), type_(type), background_(background), outside_(outside), options_(options) {
  check_cacheable(type, "cache");
  grid_ = background_grid(domain, component_count(type), background, outside, options.storage);
}

Cache::Cache(GridRef grid)
    : domain_(grid->domain()),
      type_(grid->components() == 1 ? FieldType::Scalar : FieldType::Vector),
      background_(grid->background_vector()),
      outside_(grid->outside()),
      grid_(std::move(grid)) {
  if (grid_->components() != 1 && grid_->components() != 3) throw Error("a cache holds scalars or vectors");
}

void Cache::write(const Field& f) {
  if (!f.valid()) throw Error("cachewrite: undefined field");
  if (f.type() != type_)
    throw Error(std::string("cachewrite: cannot write a ") + field_type_name(f.type()) + " into a " +
                (type_ == FieldType::Scalar ? "scalarcache" : "vectorcache"));
  // The old contents stay until the new ones exist, so a failed write loses nothing.
  grid_ = sample_to_grid(f, domain_, background_, outside_, options_);
}

Field Cache::read(Interpolation interpolation) const { return grid_field(grid_, interpolation); }

void Cache::assign(GridRef grid) {
  FELT_ASSERT(grid != nullptr);
  if (grid->components() != component_count(type_))
    throw Error("cache assignment: grid has the wrong number of components");
  domain_ = grid->domain();
  background_ = grid->background_vector();
  outside_ = grid->outside();
  grid_ = std::move(grid);
}

}  // namespace felt
