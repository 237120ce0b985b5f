// A field summing one kernel per particle (kernel.h), answered through a spatial index:
// the leaf behind particlefield(). Gridless: it composes, differentiates (the kernel
// sum's exact gradient and Hessian) and bounds itself like any field.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "field/field.h"
#include "field/leaf.h"
#include "particles/particle_set.h"

namespace felt {

class ParticleField final : public Leaf {
 public:
  // `values` holds `components` (1 or 3) numbers per particle, particle-major;
  // `radii` one kernel radius each (positive, finite). Throws felt::Error for
  // non-finite positions or values.
  ParticleField(const std::vector<Vec3>& positions, const std::vector<float>& radii, const std::vector<float>& values,
                int components, std::string what);

  size_t count() const { return h_.size(); }

  // The cell index as plain arrays, for the summing kernels.
  struct Index {
    const float *px, *py, *pz, *inv_h2, *value;
    const uint32_t* cell_start;
    size_t count;
    float radius, cell;
    Vec3 origin;
    int64_t dims[3];
  };
  Index index() const;
  // The sum of the particles' masses, value * kernel_volume(radius), per component.
  double mass(int component) const { return mass_[size_t(component)]; }

  int components() const override { return components_; }
  int max_order() const override { return components_ == 1 ? 2 : 1; }
  float difference_step() const override { return min_radius_ * 0.01f; }
  void eval(int order, const float* x, const float* y, const float* z, size_t n, float* const* out) const override;
  // Over a box of a few index cells, the sum of each particle's exact range over the
  // box (the kernel is monotone in distance); over larger boxes, the largest per-cell
  // bound of the cells (or 8^3 bricks) it covers. Outside every support: exactly 0.
  void bounds(const Bound& x, const Bound& y, const Bound& z, Bound* out) const override;
  std::string describe() const override;
  bool same_as(const Leaf& other) const override { return this == &other; }
  size_t hash() const override { return std::hash<const void*>()(this); }

 private:
  struct Range {
    int64_t lo[3], hi[3];  // cells, inclusive; lo > hi on an axis: nothing
  };
  Range cells_near(const float lo[3], const float hi[3]) const;
  void bound_box(const Interval b[3], Bound* out) const;

  int components_;
  std::string what_;
  // Particles sorted by index cell, as structure of arrays.
  std::vector<float> px_, py_, pz_, inv_h2_, h_, value_;  // value_[c * count + i]
  float max_radius_ = 0, min_radius_ = 0;
  std::array<double, 3> mass_{};
  // The index: cells of size cell_ from origin_, dims_ of them; cell_start_[c] is the
  // first sorted particle of cell c (x fastest), cell_start_[cells] = count.
  float cell_ = 1;
  Vec3 origin_;
  std::array<int64_t, 3> dims_{};
  std::vector<uint32_t> cell_start_;
  // Per cell and per component, bounds of the field anywhere in the cell (sums of the
  // positive and negative values whose supports reach it); bricks of 8^3 cells keep the
  // extremes of theirs.
  std::vector<float> cell_hi_, cell_lo_, brick_hi_, brick_lo_;
  std::array<int64_t, 3> brick_dims_{};
};

// The field of a particle attribute: sum_p a_p K(|x - x_p|; r_p). A scalar attribute
// gives a scalarfield, a vector one a vectorfield; particles without "density" count 1
// each for it. `radius` > 0 replaces the particles' radius attribute.
Field particle_field(const ParticleSet& particles, const std::string& attribute, float radius);
// Its integral for a scalar attribute, sum_p a_p kernel_volume(r_p), without building it.
double particle_mass(const ParticleSet& particles, const std::string& attribute, float radius);

}  // namespace felt
