// Caches: grids that fields are sampled into (cachewrite) and read back from as fields
// (cacheread), as in ch. 1.2.
#pragma once

#include "field/field.h"
#include "grid/brick_plan.h"
#include "grid/grid_data.h"
#include "grid/interpolation.h"

namespace felt {

// How a grid stores its values. Auto (the default) is sparse when at most a quarter of
// the bricks need values of their own (the rest constant, by the field's bounds), at
// most half on a grid that would take over 1 GiB dense, or whenever a dense grid would
// not fit in memory; dense otherwise, where random reads are fastest.
enum class Storage : unsigned char { Auto, Dense, Sparse };

// Whether a grid over `domain` with `stored_bricks` bricks of its own is stored sparsely.
bool stores_sparse(Storage storage, int64_t stored_bricks, const Domain& domain, int components);

struct GridOptions {
  Storage storage = Storage::Auto;
  ValueClamp clamp;  // scalar grids only
};

// Samples `f` at the cell centres of `domain` in parallel; bit-identical for any thread
// count. `f` must be a scalar or vector field; `background` and `outside` say what the
// grid reads beyond its cells (grid/grid_data.h). Only the bricks the field's interval
// bounds leave undecided are evaluated (brick_plan.h), so the cost follows the occupied
// volume; the others hold the bound's value.
GridRef sample_to_grid(const Field& f, const Domain& domain, Vec3 background, Outside outside = Outside::Background,
                       const GridOptions& options = {});
inline GridRef sample_to_grid(const Field& f, const Domain& domain, float background = 0.0f,
                              Outside outside = Outside::Background, const GridOptions& options = {}) {
  return sample_to_grid(f, domain, Vec3(background), outside, options);
}

// A grid all of whose cells hold the background: sparse (one constant block) unless
// `storage` asks for dense.
GridRef background_grid(const Domain& domain, int components, Vec3 background, Outside outside, Storage storage);

// The same values stored densely, for consumers of whole arrays (the memory check first);
// a dense grid itself.
GridRef densified(const GridRef& grid);

// The integral of a scalar field over a domain by the midpoint rule: the sum of its
// values at the cell centres times the cell volume (so a field cached on the same
// cells integrates to exactly the sum of its samples). Summed in double per fixed
// batch, batches added in order: bit-identical for any thread count.
double integrate(const Field& f, const Domain& domain);

// The largest value of a scalar field at the domain's cell centres; NaN if any is NaN.
double maximum_over_cells(const Field& f, const Domain& domain);

// The field that interpolates a grid (trilinear by default).
Field grid_field(const GridRef& grid, Interpolation interpolation = Interpolation::Linear);

// A named, rewritable cache, as scripts see it. Its contents are immutable snapshots:
// a field read from the cache keeps the values it was read with, even after the cache
// is written again (so cachewrite(c, cacheread(c) + 1) is well defined).
class Cache {
 public:
  // Allocates (and checks the memory limit) now, so a too-large domain fails at the
  // declaration. Contents start as the background value.
  // A scalar cache's background is background.x.
  // A cache that may be sparse allocates only its brick table here.
  Cache(const Domain& domain, FieldType type, Vec3 background, Outside outside = Outside::Background,
        const GridOptions& options = {});
  Cache(const Domain& domain, FieldType type, float background = 0.0f, Outside outside = Outside::Background,
        const GridOptions& options = {})
      : Cache(domain, type, Vec3(background), outside, options) {}
  // A cache holding an existing scalar or vector grid (its domain, background, outside).
  explicit Cache(GridRef grid);

  const Domain& domain() const { return domain_; }
  FieldType type() const { return type_; }
  const Vec3& background() const { return background_; }
  Outside outside() const { return outside_; }
  const GridOptions& options() const { return options_; }
  const GridRef& grid() const { return grid_; }

  void write(const Field& f);                                             // cachewrite
  Field read(Interpolation interpolation = Interpolation::Linear) const;  // cacheread
  // Replaces the contents with an existing grid of the same kind (e.g. from a file).
  void assign(GridRef grid);

 private:
  Domain domain_;
  FieldType type_;
  Vec3 background_;
  Outside outside_;
  GridOptions options_;
  GridRef grid_;
};

}  // namespace felt
