// Grid allocation with the memory-limit check, and the brick bounds of dense and sparse grids.
#include "grid/grid_data.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>

#include "util/error.h"
#include "util/memory_limit.h"
#include "util/parallel.h"

namespace felt {

GridData::GridData(const Domain& domain, int components, Vec3 background, Unset)
    : domain_(domain), components_(components), background_(background), to_index_(domain.world_to_index()) {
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
    : domain_(domain),
      components_(components),
      background_(background),
      to_index_(domain.world_to_index()),
      count_(size_t(domain.cell_count()) * size_t(components)),
      owner_(std::move(owner)),
      values_(values) {
  FELT_ASSERT(components == 1 || components == 3 || components == 9);
  FELT_ASSERT(values != nullptr);
}

GridData::GridData(const Domain& domain, int components, Vec3 background, SparseBricks bricks)
    : domain_(domain),
      components_(components),
      background_(background),
      to_index_(domain.world_to_index()),
      count_(size_t(domain.cell_count()) * size_t(components)),
      sparse_(std::make_unique<const SparseBricks>(std::move(bricks))) {
  FELT_ASSERT(components == 1 || components == 3 || components == 9);
  FELT_ASSERT(sparse_->bx == (nx() + kBrick - 1) / kBrick && sparse_->by == (ny() + kBrick - 1) / kBrick &&
              sparse_->bz == (nz() + kBrick - 1) / kBrick &&
              sparse_->table.size() == size_t(sparse_->bx * sparse_->by * sparse_->bz));
}

uint32_t ConstantBlocks::block_of(const float* value) {
  std::vector<uint32_t> key(nc_);
  std::memcpy(key.data(), value, nc_ * sizeof(float));
  const auto [it, inserted] = index_.try_emplace(key, count());
  if (inserted) values_.insert(values_.end(), value, value + nc_);
  return it->second;
}

void ConstantBlocks::fill(float* pool) const {
  for (uint32_t t = 0; t < count(); ++t)
    for (int64_t q = 0; q < SparseBricks::kCells; ++q)
      std::memcpy(pool + (size_t(t) * SparseBricks::kCells + size_t(q)) * nc_, &values_[t * nc_], nc_ * sizeof(float));
}

void SparseBricks::allocate(const ConstantBlocks& constants, size_t stored, int components, const std::string& what) {
  const double bricks = double(bx) * double(by) * double(bz);
  const double count = double(constants.count()) + double(stored);
  if (count >= 4294967295.0) throw Error("too many bricks for " + what);
  check_allocation(bytes(bricks, count, components), what + " (" + std::to_string(stored) + " of its " +
                                                         std::to_string(int64_t(bricks)) + " bricks stored)");
  constant_blocks = constants.count();
  blocks = uint32_t(count);
  pool.reset(new float[size_t(blocks) * size_t(kCells) * size_t(components)]);
  constants.fill(pool.get());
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

// Levels of 2x2x2 bricks of the finest, up to one brick.
void add_coarser_levels(GridData::Bricks& bricks, size_t nc) {
  while (true) {
    const GridData::BrickLevel& f = bricks.levels.back();
    if (f.nx == 1 && f.ny == 1 && f.nz == 1) break;
    GridData::BrickLevel up;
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
    bricks.levels.push_back(std::move(up));
  }
}

// Catmull-Rom's segment between p1 and p2 in Bernstein form: b0 = p1, b1 = p1 + (p2 - p0) / 6,
// b2 = p2 - (p3 - p1) / 6, b3 = p2 (the Hermite tangents (p2 - p0) / 2 and (p3 - p1) / 2, a
// third of each).
inline void to_bernstein(const float* p, size_t stride, float* b, size_t out_stride) {
  const float p0 = p[0], p1 = p[stride], p2 = p[2 * stride], p3 = p[3 * stride];
  b[0] = p1;
  b[out_stride] = p1 + (p2 - p0) * (1.0f / 6);
  b[2 * out_stride] = p2 - (p3 - p1) * (1.0f / 6);
  b[3 * out_stride] = p2;
}

// Minimum and maximum of each component of one sparse block over the cells of its brick
// inside the domain (a constant block's first cell stands for all of them).
void block_bounds(const float* block, int64_t mx, int64_t my, int64_t mz, size_t nc, bool constant, float* lo,
                  float* hi, bool& nan) {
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

const GridData::Bricks& GridData::patch_bricks() const {
  FELT_ASSERT(outside_ != Outside::Extrapolate);
  std::call_once(patches_once_, [this] {
    const size_t nc = size_t(components_);
    const int64_t n[3] = {nx(), ny(), nz()};
    int64_t np[3];
    for (int a = 0; a < 3; ++a) np[a] = periodic() ? n[a] : std::max<int64_t>(n[a] - 1, 1);
    BrickLevel fine;
    fine.cells = kBrick;
    fine.nx = (np[0] + kBrick - 1) / kBrick;
    fine.ny = (np[1] + kBrick - 1) / kBrick;
    fine.nz = (np[2] + kBrick - 1) / kBrick;
    fine.lo.assign(size_t(fine.nx * fine.ny * fine.nz) * nc, INFINITY);
    fine.hi.assign(fine.lo.size(), -INFINITY);
    // The cells patch p's taps t = 0..3 read along each axis, as the sampler's cubic
    // taps do.
    std::vector<int64_t> taps[3];
    for (int a = 0; a < 3; ++a)
      for (int64_t p = 0; p < np[a]; ++p)
        for (int t = 0; t < 4; ++t) {
          const int64_t i = p - 1 + t;
          taps[a].push_back(periodic() ? ((i % n[a]) + n[a]) % n[a] : std::clamp<int64_t>(i, 0, n[a] - 1));
        }
    // Each z-row of bricks is one batch: it writes only its own bricks. The Bernstein
    // form is separable: per row of patches (pj, pk), each cell column i along x is
    // transformed along y and z once (16 coefficients), and each patch then along x
    // from its four columns' (not all 64 taps per patch, three times over).
    PerThread<std::vector<float>> columns;
    std::atomic<bool> nan{false};
    auto bound_row = [&](std::vector<float>& yz, int64_t bk, int64_t) {
      yz.resize(size_t(n[0]) * 16);
      float t16[16], ty[16], bx_[4];
      for (int64_t pk = bk * kBrick; pk < std::min(np[2], (bk + 1) * kBrick); ++pk)
        for (int64_t pj = 0; pj < np[1]; ++pj)
          for (size_t c = 0; c < nc; ++c) {
            const int64_t* tj = &taps[1][size_t(pj) * 4];
            const int64_t* tk = &taps[2][size_t(pk) * 4];
            for (int64_t i = 0; i < n[0]; ++i) {
              for (int k = 0; k < 4; ++k)
                for (int j = 0; j < 4; ++j) t16[k * 4 + j] = at(i, tj[j], tk[k], int(c));
              for (int k = 0; k < 4; ++k) to_bernstein(t16 + 4 * k, 1, ty + 4 * k, 1);  // along y
              float* out = &yz[size_t(i) * 16];
              for (int j = 0; j < 4; ++j) to_bernstein(ty + j, 4, out + j, 4);  // along z
            }
            for (int64_t pi = 0; pi < np[0]; ++pi) {
              const int64_t* ti = &taps[0][size_t(pi) * 4];
              const size_t brick = size_t(((pk / kBrick) * fine.ny + pj / kBrick) * fine.nx + pi / kBrick) * nc;
              float lo = fine.lo[brick + c], hi = fine.hi[brick + c];
              for (int q = 0; q < 16; ++q) {
                const float column[4] = {yz[size_t(ti[0]) * 16 + size_t(q)], yz[size_t(ti[1]) * 16 + size_t(q)],
                                         yz[size_t(ti[2]) * 16 + size_t(q)], yz[size_t(ti[3]) * 16 + size_t(q)]};
                to_bernstein(column, 1, bx_, 1);  // along x
                for (const float b : bx_) {
                  if (std::isnan(b)) nan = true;
                  lo = std::min(lo, b);
                  hi = std::max(hi, b);
                }
              }
              fine.lo[brick + c] = lo;
              fine.hi[brick + c] = hi;
            }
          }
    };
    // Isolated: this runs under call_once, and may be asked for from inside a parallel loop.
    isolated([&] { for_each_batch(fine.nz, 1, columns, bound_row); });
    patches_.has_nan = nan;
    patches_.levels.push_back(std::move(fine));
    add_coarser_levels(patches_, nc);
  });
  return patches_;
}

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
                         std::min(kBrick, ny() - bj * kBrick), std::min(kBrick, nz() - bk * kBrick), nc,
                         block < s.constant_blocks, &fine.lo[b * nc], &fine.hi[b * nc], bricks_.has_nan);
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
    add_coarser_levels(bricks_, nc);
  });
  return bricks_;
}

}  // namespace felt
