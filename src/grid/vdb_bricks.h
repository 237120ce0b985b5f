// OpenVDB trees to FELT's sparse bricks (for the .cpp files that use OpenVDB only): a
// brick of 8^3 cells is read voxel by voxel only where the tree has a leaf (or OpenVDB tiles of
// different values) under it.
#pragma once

#include <openvdb/openvdb.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "grid/grid_data.h"
#include "util/error.h"
#include "util/memory_limit.h"

namespace felt {

// Which bricks of `domain` (cell (0,0,0) at voxel `first`) must be read voxel by voxel:
// those whose corners meet a leaf, or OpenVDB tiles (and background) of different values. A brick
// overlaps at most the eight leaf-sized cells of the tree its corners lie in, so its
// corners decide. Returns the table with 0 for a constant brick and 1 for a read one;
// `blocks` counts the read ones.
template <class GridT>
SparseBricks sparse_layout(const GridT& grid, const Domain& domain, openvdb::Coord first) {
  SparseBricks s = SparseBricks::over(domain);
  constexpr int64_t K = SparseBricks::kSide;
  check_allocation(double(s.bx) * double(s.by) * double(s.bz) * sizeof(uint32_t),
                   "the brick table of a grid over " + domain.describe());
  s.table.assign(size_t(s.bx * s.by * s.bz), 0);
  auto acc = grid.getConstAccessor();
  const int64_t n[3] = {domain.cells()[0], domain.cells()[1], domain.cells()[2]};
  for (int64_t bk = 0; bk < s.bz; ++bk)
    for (int64_t bj = 0; bj < s.by; ++bj)
      for (int64_t bi = 0; bi < s.bx; ++bi) {
        bool read = false;
        typename GridT::ValueType first_value{};
        for (int c = 0; c < 8 && !read; ++c) {
          const openvdb::Coord at = first.offsetBy(int(c & 1 ? std::min(bi * K + K, n[0]) - 1 : bi * K),
                                                   int(c & 2 ? std::min(bj * K + K, n[1]) - 1 : bj * K),
                                                   int(c & 4 ? std::min(bk * K + K, n[2]) - 1 : bk * K));
          if (acc.probeConstLeaf(at)) read = true;
          const auto v = acc.getValue(at);
          if (c == 0) first_value = v;
          else if (!(v == first_value)) read = true;
        }
        if (read) {
          s.table[size_t((bk * s.by + bj) * s.bx + bi)] = 1;
          ++s.blocks;
        }
      }
  return s;
}

// A sparse grid from the layout above: constant bricks share blocks by value, read ones
// get their cells from get(i, j, k, out components).
template <class Get>
inline std::shared_ptr<GridData> read_sparse(SparseBricks& s, const Domain& domain, int nc, Vec3 background, Get get) {
  constexpr int64_t K = SparseBricks::kSide;
  const int64_t n[3] = {domain.cells()[0], domain.cells()[1], domain.cells()[2]};
  const size_t stored = s.blocks;
  // Constant blocks first, by value (at most one per brick).
  ConstantBlocks constants(nc);
  std::vector<uint32_t> which(s.table.size(), 0);
  for (int64_t bk = 0; bk < s.bz; ++bk)
    for (int64_t bj = 0; bj < s.by; ++bj)
      for (int64_t bi = 0; bi < s.bx; ++bi) {
        const size_t b = size_t((bk * s.by + bj) * s.bx + bi);
        if (s.table[b]) continue;
        float v[3] = {};
        get(bi * K, bj * K, bk * K, v);
        which[b] = constants.block_of(v);
      }
  s.allocate(constants, stored, nc, "a sparse grid over " + domain.describe());
  const size_t block_floats = size_t(SparseBricks::kCells) * size_t(nc);
  uint32_t next = s.constant_blocks;
  for (int64_t bk = 0; bk < s.bz; ++bk)
    for (int64_t bj = 0; bj < s.by; ++bj)
      for (int64_t bi = 0; bi < s.bx; ++bi) {
        const size_t b = size_t((bk * s.by + bj) * s.bx + bi);
        if (!s.table[b]) {
          s.table[b] = which[b];
          continue;
        }
        s.table[b] = next;
        float* block = s.pool.get() + size_t(next++) * block_floats;
        std::fill(block, block + block_floats, background.x);  // cells beyond the domain: never read
        for (int64_t k = bk * K; k < std::min(bk * K + K, n[2]); ++k)
          for (int64_t j = bj * K; j < std::min(bj * K + K, n[1]); ++j)
            for (int64_t i = bi * K; i < std::min(bi * K + K, n[0]); ++i)
              get(i, j, k, block + SparseBricks::in_brick(i, j, k) * size_t(nc));
      }
  return std::make_shared<GridData>(domain, nc, background, std::move(s));
}

}  // namespace felt
