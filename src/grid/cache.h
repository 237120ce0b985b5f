// Caches: grids that fields are sampled into (cachewrite) and read back from as fields
// (cacheread), as in ch. 1.2.
#pragma once

#include "field/field.h"
#include "grid/grid_data.h"
#include "grid/interpolation.h"

namespace felt {

// Samples `f` at every cell centre of `domain` in parallel; bit-identical for any
// thread count. `f` must be a scalar or vector field; `background` and `outside` say
// what the grid reads beyond its cells (grid/grid_data.h).
GridRef sample_to_grid(const Field& f, const Domain& domain, Vec3 background, Outside outside = Outside::Background);
inline GridRef sample_to_grid(const Field& f, const Domain& domain, float background = 0.0f,
                              Outside outside = Outside::Background) {
  return sample_to_grid(f, domain, Vec3(background), outside);
}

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
  Cache(const Domain& domain, FieldType type, Vec3 background, Outside outside = Outside::Background);
  Cache(const Domain& domain, FieldType type, float background = 0.0f, Outside outside = Outside::Background)
      : Cache(domain, type, Vec3(background), outside) {}
  // A cache holding an existing scalar or vector grid (its domain, background, outside).
  explicit Cache(GridRef grid);

  const Domain& domain() const { return domain_; }
  FieldType type() const { return type_; }
  const Vec3& background() const { return background_; }
  Outside outside() const { return outside_; }
  const GridRef& grid() const { return grid_; }

  void write(const Field& f);  // cachewrite
  Field read(Interpolation interpolation = Interpolation::Linear) const;  // cacheread
  // Replaces the contents with an existing grid of the same kind (e.g. from a file).
  void assign(GridRef grid);

 private:
  Domain domain_;
  FieldType type_;
  Vec3 background_;
  Outside outside_;
  GridRef grid_;
};

}  // namespace felt
