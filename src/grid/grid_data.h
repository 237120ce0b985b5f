// Immutable samples of a field at the cell centres of a domain, stored densely or in
// sparse bricks.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "math/domain.h"
#include "util/error.h"

namespace felt {

// What a grid reads beyond its outermost cell centres.
enum class Outside : unsigned char {
  Background,   // held at the outermost centres' values to the domain's faces, then the
                // background value (per component for vector grids)
  Periodic,     // repeats across space, the cell after the last along an axis being the first
                // (spectral noise and fftdivfree's periodic velocities are built that way)
  Extrapolate,  // continued linearly from the outermost centres (the interpolant's value
                // and slope at the nearest point of their hull) to all of space: exact for
                // affine fields, so a cached map (SELMA) stays right where points are
                // traced out of the domain
};

// A sparse grid's storage: the domain cut into bricks of 8^3 cells (the last along an
// axis partial), each brick's table entry naming a block of 512 cells in one pool. The
// first `constant_blocks` blocks are constant (the background, a level set's clamped band, any
// value a whole brick holds), shared by every brick that holds that value, so a read
// never asks whether its brick is stored: it always finds a block. Inside a block cells
// are x-fastest, components interleaved; cells of a partial brick beyond the domain are
// never read.
struct SparseBricks {
  static constexpr int64_t kSide = 8;
  static constexpr int64_t kCells = kSide * kSide * kSide;
  int64_t bx = 0, by = 0, bz = 0;  // bricks along each axis
  uint32_t constant_blocks = 0;    // blocks [0, constant_blocks) are constant
  uint32_t blocks = 0;             // blocks in the pool, the constant ones included
  std::vector<uint32_t> table;     // [(bk * by + bj) * bx + bi] -> block
  std::unique_ptr<float[]> pool;   // blocks * kCells * components floats

  size_t brick_index(int64_t i, int64_t j, int64_t k) const {
    return size_t(((k >> 3) * by + (j >> 3)) * bx + (i >> 3));
  }
  static size_t in_brick(int64_t i, int64_t j, int64_t k) {
    return size_t(((k & 7) * kSide + (j & 7)) * kSide + (i & 7));
  }
  size_t stored() const { return blocks - constant_blocks; }
  // Checks the memory limit for the table and the constant blocks plus `stored` more
  // (an error naming `what` and the bricks stored if over it), then allocates the pool
  // with the constant blocks written first.
  void allocate(const class ConstantBlocks& constants, size_t stored, int components, const std::string& what);
  // The bricks over a domain's cells, their table not yet allocated.
  static SparseBricks over(const Domain& domain) {
    SparseBricks s;
    s.bx = (domain.cells()[0] + kSide - 1) / kSide;
    s.by = (domain.cells()[1] + kSide - 1) / kSide;
    s.bz = (domain.cells()[2] + kSide - 1) / kSide;
    return s;
  }
  // The bytes a sparse grid of `blocks` blocks over `bricks` bricks takes.
  static double bytes(double bricks, double blocks, int components) {
    return bricks * sizeof(uint32_t) + blocks * double(kCells) * components * sizeof(float);
  }
};

// The constant blocks of a sparse grid being built: one per distinct value (by its
// bits), numbered in order of first use.
class ConstantBlocks {
 public:
  explicit ConstantBlocks(int components) : nc_(size_t(components)) {}
  uint32_t block_of(const float* value);
  uint32_t count() const { return uint32_t(values_.size() / nc_); }
  // Writes the blocks, each cell holding its value, at the start of a pool.
  void fill(float* pool) const;

 private:
  size_t nc_;
  std::map<std::vector<uint32_t>, uint32_t> index_;
  std::vector<float> values_;
};

// Values of a dense grid are stored x-fastest, components interleaved: value (i,j,k,c)
// is at ((k * ny + j) * nx + i) * components + c. A sparse grid answers at() and
// cell() the same values from its bricks; data() is for dense grids only.
class GridData {
 public:
  // Checks the memory limit before allocating; throws felt::Error if over it.
  // A vector grid's background is a vector; a scalar grid's is background.x, a matrix
  // grid's background.x in every entry.
  GridData(const Domain& domain, int components, Vec3 background);
  GridData(const Domain& domain, int components, float background) : GridData(domain, components, Vec3(background)) {}
  // The same, values left unset: for a producer that writes every one of them before
  // the grid is read (saves a pass over memory that is about to be overwritten).
  struct Unset {};
  GridData(const Domain& domain, int components, Vec3 background, Unset);
  GridData(const Domain& domain, int components, float background, Unset u)
      : GridData(domain, components, Vec3(background), u) {}
  // Values in memory another owner keeps alive (a NumPy array, through `owner`), in the
  // layout below: nothing is allocated or copied. The owner must not change them while
  // the grid lives.
  GridData(const Domain& domain, int components, Vec3 background, const float* values,
           std::shared_ptr<const void> owner);
  // A sparse grid over these bricks (allocated, and checked, by their producer).
  GridData(const Domain& domain, int components, Vec3 background, SparseBricks bricks);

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

  bool sparse() const { return sparse_ != nullptr; }
  const SparseBricks& sparse_bricks() const {
    FELT_ASSERT(sparse_ != nullptr);
    return *sparse_;
  }
  // The bytes the values take (a sparse grid's table and blocks).
  double storage_bytes() const;
  // "dense, 1.00 MiB" or "sparse, 12 of 512 bricks stored, 25.1 KiB".
  std::string describe_storage() const;

  size_t offset(int64_t i, int64_t j, int64_t k) const { return size_t(((k * ny() + j) * nx() + i) * components_); }
  // The components of cell (i, j, k), dense or sparse.
  const float* cell(int64_t i, int64_t j, int64_t k) const {
    if (!sparse_) return values_ + offset(i, j, k);
    const SparseBricks& s = *sparse_;
    return s.pool.get() +
           (size_t(s.table[s.brick_index(i, j, k)]) * SparseBricks::kCells + SparseBricks::in_brick(i, j, k)) *
               size_t(components_);
  }
  float at(int64_t i, int64_t j, int64_t k, int c = 0) const { return cell(i, j, k)[c]; }
  const float* data() const {
    FELT_ASSERT(!sparse_);
    return values_;
  }
  // Mutable access is for the producer (cachewrite, file readers) before the grid is
  // shared; once inside a field graph a GridData is never written again. Not for a grid
  // over borrowed values.
  float* mutable_data() {
    FELT_ASSERT(owned_ != nullptr && !sparse_);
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
  // The same levels over Catmull-Rom patches, for cubic reads: patch p along an axis
  // spans centres p and p + 1 (a periodic grid's last wraps to the first; an axis of one
  // cell has one patch), bounded by its 64 Bernstein coefficients, between which the
  // tricubic lies (the convex hull property). Not for extrapolating grids. Built on first
  // use, in parallel.
  const Bricks& patch_bricks() const;

 private:
  Domain domain_;
  int components_;
  Vec3 background_;
  Outside outside_ = Outside::Background;
  Domain::Affine to_index_;
  size_t count_ = 0;
  std::unique_ptr<float[]> owned_;     // the values, unless borrowed
  std::shared_ptr<const void> owner_;  // keeps borrowed values alive
  const float* values_ = nullptr;
  std::unique_ptr<const SparseBricks> sparse_;  // the values, if sparse
  mutable std::once_flag bricks_once_, patches_once_;
  mutable Bricks bricks_, patches_;
};

using GridRef = std::shared_ptr<const GridData>;

}  // namespace felt
