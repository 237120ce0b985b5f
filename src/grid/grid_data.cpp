// Grid allocation with the memory-limit check, and the brick bounds of dense and sparse grids.
#include "grid/grid_data.h"

#include <algorithm>
#include <cmath>

#include "util/error.h"
#include "util/memory_limit.h"

namespace felt {

GridData::GridData(const Domain& domain, int components, Vec3 background, Unset)
    : domain_(domain), components_(components), background_(background),
      to_index_(domain.world_to_index()) {
  FELT_ASSERT(components == 1 || components == 3 || components == 9);
  const double count = double(domain.cell_count()) * components;
  const char* kind = components == 1 ? "scalarcache" : (components == 3 ? "vectorcache" : "matrixcache");
  check_allocation(count * sizeof(float), std::string("a ") + kind + " over " + domain.describe());
  count_ = size_t(count);
  owned_.reset(new float[count_]);  // default-initialised: unset
  values_ = owned_.get();
}

GridData::GridData(const Domain& domain, int components, Vec3 background)
    : GridData(domain, components, background, Unset{}) {
  for (size_t i = 0; i < count_; ++i) owned_[i] = this->background(int(i % size_t(components)));
}

GridData::GridData(const Domain& domain, int components, Vec3 background, const float* values,
                   std::shared_ptr<const void> owner)
    : domain_(domain), components_(components), background_(background), to_index_(domain.world_to_index()),
      count_(size_t(domain.cell_count()) * size_t(components)), owner_(std::move(owner)), values_(values) {
  FELT_ASSERT(components == 1 || components == 3 || components == 9);
  FELT_ASSERT(values != nullptr);
}

GridData::GridData(const Domain& domain, int components, Vec3 background, SparseBricks bricks)
    : domain_(domain), components_(components), background_(background), to_index_(domain.world_to_index()),
      count_(size_t(domain.cell_count()) * size_t(components)),
      sparse_(std::make_unique<const SparseBricks>(std::move(bricks))) {
  FELT_ASSERT(components == 1 || components == 3 || components == 9);
  FELT_ASSERT(sparse_->bx == (nx() + kBrick - 1) / kBrick && sparse_->by == (ny() + kBrick - 1) / kBrick &&
              sparse_->bz == (nz() + kBrick - 1) / kBrick && sparse_->table.size() == size_t(sparse_->bx * sparse_->by * sparse_->bz));
}

double GridData::storage_bytes() const {
  if (!sparse_) return double(count_) * sizeof(float);
  return SparseBricks::bytes(double(sparse_->table.size()), sparse_->blocks, components_);
}

std::string GridData::describe_storage() const {
  if (!sparse_) return "dense, " + format_bytes(storage_bytes());
  return "sparse, " + std::to_string(sparse_->stored()) + " of " + std::to_string(sparse_->table.size()) +
         " bricks stored, " + format_bytes(storage_bytes());
}

namespace {

// Minimum and maximum of each component of one sparse block over the cells of its brick
// inside the domain (a constant block's first cell stands for all of them).
void block_bounds(const float* block, int64_t mx, int64_t my, int64_t mz, size_t nc, bool constant, float* lo, float* hi,
                  bool& nan) {
  for (int64_t k = 0; k < (constant ? 1 : mz); ++k)
    for (int64_t j = 0; j < (constant ? 1 : my); ++j)
      for (int64_t i = 0; i < (constant ? 1 : mx); ++i) {
        const float* v = block + SparseBricks::in_brick(i, j, k) * nc;
        for (size_t c = 0; c < nc; ++c) {
          if (std::isnan(v[c])) nan = true;
          lo[c] = std::min(lo[c], v[c]);
          hi[c] = std::max(hi[c], v[c]);
        }
      }
}

}  // namespace

const GridData::Bricks& GridData::bricks() const {
  std::call_once(bricks_once_, [this] {
    const size_t nc = size_t(components_);
    BrickLevel fine;
    fine.cells = kBrick;
    fine.nx = (nx() + kBrick - 1) / kBrick;
    fine.ny = (ny() + kBrick - 1) / kBrick;
    fine.nz = (nz() + kBrick - 1) / kBrick;
    const size_t n = size_t(fine.nx * fine.ny * fine.nz) * nc;
    fine.lo.assign(n, INFINITY);
    fine.hi.assign(n, -INFINITY);
    if (sparse_) {
      // A sparse grid's bricks are its blocks: each is bounded once, from its own cells.
      const SparseBricks& s = *sparse_;
      for (int64_t bk = 0; bk < fine.nz; ++bk)
        for (int64_t bj = 0; bj < fine.ny; ++bj)
          for (int64_t bi = 0; bi < fine.nx; ++bi) {
            const size_t b = size_t((bk * fine.ny + bj) * fine.nx + bi);
            const uint32_t block = s.table[b];
            block_bounds(s.pool.get() + size_t(block) * SparseBricks::kCells * nc, std::min(kBrick, nx() - bi * kBrick),
                         std::min(kBrick, ny() - bj * kBrick), std::min(kBrick, nz() - bk * kBrick), nc, block < s.tiles,
                         &fine.lo[b * nc], &fine.hi[b * nc], bricks_.has_nan);
          }
    }
    for (int64_t k = 0; k < (sparse_ ? 0 : nz()); ++k)
      for (int64_t j = 0; j < ny(); ++j) {
        const int64_t row = ((k / kBrick) * fine.ny + j / kBrick) * fine.nx;
        for (int64_t i = 0; i < nx(); ++i) {
          const size_t brick = size_t(row + i / kBrick) * nc;
          const float* v = values_ + offset(i, j, k);
          for (size_t c = 0; c < nc; ++c) {
            if (std::isnan(v[c])) bricks_.has_nan = true;
            fine.lo[brick + c] = std::min(fine.lo[brick + c], v[c]);  // NaN loses
            fine.hi[brick + c] = std::max(fine.hi[brick + c], v[c]);
          }
        }
      }
    bricks_.levels.push_back(std::move(fine));
    while (true) {
      const BrickLevel& f = bricks_.levels.back();
      if (f.nx == 1 && f.ny == 1 && f.nz == 1) break;
      BrickLevel up;
      up.cells = f.cells * 2;
      up.nx = (f.nx + 1) / 2;
      up.ny = (f.ny + 1) / 2;
      up.nz = (f.nz + 1) / 2;
      up.lo.assign(size_t(up.nx * up.ny * up.nz) * nc, INFINITY);
      up.hi.assign(up.lo.size(), -INFINITY);
      for (int64_t k = 0; k < f.nz; ++k)
        for (int64_t j = 0; j < f.ny; ++j)
          for (int64_t i = 0; i < f.nx; ++i) {
            const size_t from = size_t((k * f.ny + j) * f.nx + i) * nc;
            const size_t to = size_t(((k / 2) * up.ny + j / 2) * up.nx + i / 2) * nc;
            for (size_t c = 0; c < nc; ++c) {
              up.lo[to + c] = std::min(up.lo[to + c], f.lo[from + c]);
              up.hi[to + c] = std::max(up.hi[to + c], f.hi[from + c]);
            }
          }
      bricks_.levels.push_back(std::move(up));
    }
  });
  return bricks_;
}

}  // namespace felt
