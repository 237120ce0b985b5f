// Immutable dense samples of a field at the cell centres of a domain.
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "math/domain.h"
#include "util/error.h"

namespace felt {

// What a grid reads beyond its outermost cell centres.
enum class Outside : unsigned char {
  Background,   // held at the outermost centres' values to the domain's faces, then the
                // background value (per component for vector grids)
  Periodic,     // tiles space, the cell after the last along an axis being the first
                // (spectral noise and fftdivfree's periodic velocities are built that way)
  Extrapolate,  // continued linearly from the outermost centres (the interpolant's value
                // and slope at the nearest point of their hull) to all of space: exact for
                // affine fields, so a cached map (SELMA) stays right where points are
                // traced out of the domain
};

// Values are stored x-fastest, components interleaved: value (i,j,k,c) is at
// ((k * ny + j) * nx + i) * components + c.
class GridData {
 public:
  // Checks the memory limit before allocating; throws felt::Error if over it.
  // A vector grid's background is a vector; a scalar grid's is background.x, a matrix
  // grid's background.x in every entry.
  GridData(const Domain& domain, int components, Vec3 background);
  GridData(const Domain& domain, int components, float background)
      : GridData(domain, components, Vec3(background)) {}
  // The same, values left unset: for a producer that writes every one of them before
  // the grid is read (saves a pass over memory that is about to be overwritten).
  struct Unset {};
  GridData(const Domain& domain, int components, Vec3 background, Unset);
  GridData(const Domain& domain, int components, float background, Unset u)
      : GridData(domain, components, Vec3(background), u) {}
  // Values in memory another owner keeps alive (a NumPy array, through `owner`), in the
  // layout below: nothing is allocated or copied. The owner must not change them while
  // the grid lives.
  GridData(const Domain& domain, int components, Vec3 background, const float* values, std::shared_ptr<const void> owner);

  const Domain& domain() const { return domain_; }
  int components() const { return components_; }
  float background(int c = 0) const { return components_ == 3 ? background_[c] : background_.x; }
  const Vec3& background_vector() const { return background_; }
  Outside outside() const { return outside_; }
  bool periodic() const { return outside_ == Outside::Periodic; }
  const Domain::Affine& world_to_index() const { return to_index_; }
  int64_t nx() const { return domain_.cells()[0]; }
  int64_t ny() const { return domain_.cells()[1]; }
  int64_t nz() const { return domain_.cells()[2]; }
  size_t value_count() const { return count_; }

  size_t offset(int64_t i, int64_t j, int64_t k) const {
    return size_t(((k * ny() + j) * nx() + i) * components_);
  }
  float at(int64_t i, int64_t j, int64_t k, int c = 0) const { return values_[offset(i, j, k) + size_t(c)]; }
  const float* data() const { return values_; }
  // Mutable access is for the producer (cachewrite, file readers) before the grid is
  // shared; once inside a field graph a GridData is never written again. Not for a grid
  // over borrowed values.
  float* mutable_data() {
    FELT_ASSERT(owned_ != nullptr);
    return owned_.get();
  }
  void set_outside(Outside outside) { outside_ = outside; }

  // Per-component minimum and maximum over bricks of kBrick^3 cells (the last bricks
  // along an axis may be partial), and over ever coarser bricks of 2x2x2 of those, up
  // to one brick: any box is then bounded from a few dozen bricks of a suitable level.
  // Built on first use, thread-safely; only for a grid that is no longer written.
  static constexpr int64_t kBrick = 8;
  struct BrickLevel {
    int64_t nx = 0, ny = 0, nz = 0;  // bricks along each axis
    int64_t cells = 0;               // cells along an axis per brick
    std::vector<float> lo, hi;       // [((k * ny + j) * nx + i) * components + c]
  };
  struct Bricks {
    std::vector<BrickLevel> levels;  // finest first; the last has one brick
    bool has_nan = false;            // some cell holds NaN
  };
  const Bricks& bricks() const;

 private:
  Domain domain_;
  int components_;
  Vec3 background_;
  Outside outside_ = Outside::Background;
  Domain::Affine to_index_;
  size_t count_ = 0;
  std::unique_ptr<float[]> owned_;  // the values, unless borrowed
  std::shared_ptr<const void> owner_;  // keeps borrowed values alive
  const float* values_ = nullptr;
  mutable std::once_flag bricks_once_;
  mutable Bricks bricks_;
};

using GridRef = std::shared_ptr<const GridData>;

}  // namespace felt
