// OpenVDB reading and writing of FELT grids, dense or sparse (bricks are OpenVDB's leaves).
#include "grid/vdb_io.h"

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "grid/cache.h"
#include "grid/vdb_bricks.h"
#include "grid/vdb_check.h"
#include "grid/vdb_file.h"
#include "grid/vdb_transform.h"
#include "math/rotation.h"
#include "util/allocation_budget.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/input_file.h"
#include "util/memory_limit.h"

namespace felt {

void init_vdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

namespace {

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class GridT, class Get>
typename GridT::Ptr to_vdb(const GridData& g, typename GridT::ValueType background, Get get) {
  auto grid = GridT::create(background);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(index_to_world_matrix(g.domain())));
  auto acc = grid->getAccessor();
  auto put = [&](int64_t i, int64_t j, int64_t k) {
    bool differs = false;
    const auto v = get(i, j, k, differs);
    if (differs) acc.setValue(openvdb::Coord(int(i), int(j), int(k)), v);
  };
  if (!g.sparse()) {
    for (int64_t k = 0; k < g.nz(); ++k)
      for (int64_t j = 0; j < g.ny(); ++j)
        for (int64_t i = 0; i < g.nx(); ++i) put(i, j, k);
  } else {
    // Brick by brick, never densified: a stored brick becomes a leaf (OpenVDB's leaves
    // are FELT's 8^3 bricks, at the same index origins), a whole constant one other than
    // the background a leaf-sized tile; the background is left out.
    const SparseBricks& s = g.sparse_bricks();
    constexpr int64_t K = SparseBricks::kSide;
    for (int64_t bk = 0; bk < s.bz; ++bk)
      for (int64_t bj = 0; bj < s.by; ++bj)
        for (int64_t bi = 0; bi < s.bx; ++bi) {
          const int64_t i0 = bi * K, j0 = bj * K, k0 = bk * K;
          const int64_t i1 = std::min(i0 + K, g.nx()), j1 = std::min(j0 + K, g.ny()), k1 = std::min(k0 + K, g.nz());
          if (s.table[size_t((bk * s.by + bj) * s.bx + bi)] < s.constant_blocks) {
            bool differs = false;
            const auto v = get(i0, j0, k0, differs);
            if (!differs) continue;
            if (i1 - i0 == K && j1 - j0 == K && k1 - k0 == K) {
              grid->tree().addTile(1, openvdb::Coord(int(i0), int(j0), int(k0)), v, true);
              continue;
            }
          }
          for (int64_t k = k0; k < k1; ++k)
            for (int64_t j = j0; j < j1; ++j)
              for (int64_t i = i0; i < i1; ++i) put(i, j, k);
        }
  }
  const Domain& d = g.domain();
  grid->insertMeta("felt_origin", openvdb::Vec3DMetadata(openvdb::Vec3d(d.origin().x, d.origin().y, d.origin().z)));
  grid->insertMeta("felt_lengths", openvdb::Vec3DMetadata(openvdb::Vec3d(d.lengths().x, d.lengths().y, d.lengths().z)));
  grid->insertMeta("felt_orientation",
                   openvdb::Vec3DMetadata(openvdb::Vec3d(d.orientation().x, d.orientation().y, d.orientation().z)));
  grid->insertMeta("felt_cells",
                   openvdb::Vec3IMetadata(openvdb::Vec3i(int(d.cells()[0]), int(d.cells()[1]), int(d.cells()[2]))));
  // A grid that repeats across space (fftdivfree's periodic velocities, fftnoise) reads back
  // tiling, an extrapolating one (a SELMA map) extrapolating.
  if (g.periodic()) grid->insertMeta("felt_periodic", openvdb::BoolMetadata(true));
  if (g.outside() == Outside::Extrapolate) grid->insertMeta("felt_extrapolate", openvdb::BoolMetadata(true));
  return grid;
}

// The domain of a grid: FELT's own metadata if present, else the transform and the
// bounding box of the active voxels. Returns the index of cell (0,0,0) in `first`.
Domain domain_of(const openvdb::GridBase& grid, openvdb::Coord& first, const std::string& path) {
  const auto origin = grid.getMetadata<openvdb::Vec3DMetadata>("felt_origin");
  const auto lengths = grid.getMetadata<openvdb::Vec3DMetadata>("felt_lengths");
  const auto orient = grid.getMetadata<openvdb::Vec3DMetadata>("felt_orientation");
  const auto cells = grid.getMetadata<openvdb::Vec3IMetadata>("felt_cells");
  if (origin && lengths && orient && cells) {
    const auto o = origin->value(), l = lengths->value(), r = orient->value();
    const auto c = cells->value();
    first = openvdb::Coord(0, 0, 0);
    return Domain::with_cells(Vec3(float(o[0]), float(o[1]), float(o[2])), Vec3(float(l[0]), float(l[1]), float(l[2])),
                              Vec3(float(r[0]), float(r[1]), float(r[2])), {c[0], c[1], c[2]});
  }
  const auto map = grid.transform().baseMap();
  if (!map->isLinear())
    throw Error("'" + path + "': grid '" + grid.getName() + "' has a non-linear (frustum) transform");
  const openvdb::Mat4d m = map->getAffineMap()->getMat4();
  Mat3 rot;
  Vec3 h;
  for (int i = 0; i < 3; ++i) {
    const double len = std::sqrt(m(i, 0) * m(i, 0) + m(i, 1) * m(i, 1) + m(i, 2) * m(i, 2));
    if (!(len > 0)) throw Error("'" + path + "': grid '" + grid.getName() + "' has a degenerate transform");
    h[i] = float(len);
    for (int j = 0; j < 3; ++j) rot.m[j][i] = float(m(i, j) / len);
  }
  const Mat3 rtr = rot.transposed() * rot;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::fabs(rtr.m[i][j] - (i == j ? 1.0f : 0.0f)) > 1e-4f)
        throw Error("'" + path + "': grid '" + grid.getName() +
                    "' has a sheared transform, which FELT domains cannot represent");
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  if (box.empty()) throw Error("'" + path + "': grid '" + grid.getName() + "' has no active voxels");
  first = box.min();
  const openvdb::Coord dim = box.dim();
  Vec3 corner;  // world position of index (min - 0.5)
  for (int j = 0; j < 3; ++j) {
    double w = m(3, j);
    for (int i = 0; i < 3; ++i) w += (double(first[i]) - 0.5) * m(i, j);
    corner[j] = float(w);
  }
  const Vec3 len(float(dim[0]) * h.x, float(dim[1]) * h.y, float(dim[2]) * h.z);
  return Domain::with_cells(corner, len, rotation_vector(rot), {dim[0], dim[1], dim[2]});
}

// OpenVDB's messages quote what it read; from a corrupt file that is binary junk, up
// to megabytes of it. Keep a line of printable text.
std::string clean_message(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (out.size() >= 200) return out + "...";
    out += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
  }
  return out;
}

// The bytes a valid file can need in memory: leaf data compresses (zip, blosc, active
// masks), so allow generously more than the file, within the memory limit.
size_t read_budget(const std::string& path) {
  std::error_code ec;
  const double size = double(std::filesystem::file_size(path, ec));
  return size_t(std::min(double(memory_limit_bytes()), 256.0 * (1 << 20) + 256.0 * size));
}

}  // namespace

// Grids follow their descriptors, so OpenVDB's stream reader reads a checked copy
// front to back: no delayed loading (which first copies the whole file into a
// temporary directory, left behind if interrupted) and no seeks to trusted offsets.
openvdb::GridPtrVecPtr read_vdb_grids(const std::string& path) {
  require_readable(path);
  std::istringstream bytes(checked_vdb_bytes(path), std::ios::binary);
  // OpenVDB's loops over counts read from the file do not stop at its end (a corrupt
  // tile count spins through billions of failed reads): a short read throws instead.
  bytes.exceptions(std::ios::failbit | std::ios::badbit);
  init_vdb();
  AllocationBudget budget(read_budget(path));
  try {
    openvdb::io::Stream stream(bytes, /*delayLoad=*/false);
    return stream.getGrids();
  } catch (const std::bad_alloc&) {
    if (!budget.exceeded()) throw;
    throw Error("cannot read '" + path +
                "': it is corrupt (reading it asked for more memory than a file of its size can explain)");
  } catch (const std::ios_base::failure&) {
    throw Error("cannot read '" + path + "': it is corrupt (its grid data ends before its counts say)");
  } catch (const openvdb::Exception& e) {
    throw Error("cannot read '" + path + "': " + clean_message(e.what()));
  } catch (const std::exception& e) {
    throw Error("cannot read '" + path + "': it is corrupt (" + clean_message(e.what()) + ")");
  }
}

void write_vdb_grids(const std::string& path, const openvdb::GridPtrVec& grids) {
  write_atomically(path, [&](const std::string& temp) {
    try {
      openvdb::io::File file(temp);
      file.write(grids);
      file.close();
    } catch (const openvdb::Exception& e) { throw Error("cannot write '" + path + "': " + e.what()); }
  });
}

void write_vdb(const std::string& path, const std::vector<std::pair<std::string, GridRef>>& grids) {
  init_vdb();
  openvdb::GridPtrVec out;
  for (const auto& entry : grids) {
    // Named, not a structured binding: lambdas below capture it (clang 14 cannot).
    const std::string& name = entry.first;
    const GridRef& g = entry.second;
    openvdb::GridBase::Ptr base;
    if (g->components() == 1) {
      const float bg = g->background();
      base = to_vdb<openvdb::FloatGrid>(*g, bg, [&](int64_t i, int64_t j, int64_t k, bool& differs) {
        const float v = g->at(i, j, k);
        differs = !same_bits(v, bg);
        return v;
      });
    } else if (g->components() == 3) {
      const Vec3 bg = g->background_vector();
      base = to_vdb<openvdb::Vec3SGrid>(
          *g, openvdb::Vec3s(bg.x, bg.y, bg.z), [&](int64_t i, int64_t j, int64_t k, bool& differs) {
            const openvdb::Vec3s v(g->at(i, j, k, 0), g->at(i, j, k, 1), g->at(i, j, k, 2));
            differs = !same_bits(v[0], bg.x) || !same_bits(v[1], bg.y) || !same_bits(v[2], bg.z);
            return v;
          });
      // Velocities as Houdini writes them, so its solvers and Blender read them as such.
      base->setVectorType(openvdb::VEC_CONTRAVARIANT_RELATIVE);
    } else {
      throw Error("only scalar and vector caches can be written to .vdb");
    }
    // A scalar with background 0 is a density (a fog volume, as Houdini and Blender
    // expect of density grids); one with another background (a level set positive inside)
    // is not OpenVDB's level set (negative inside), so it stays of unknown class.
    if (g->components() == 1 && g->background() == 0.0f) base->setGridClass(openvdb::GRID_FOG_VOLUME);
    base->setName(name);
    out.push_back(base);
  }
  write_vdb_grids(path, out);
}

std::vector<std::string> vdb_grid_names(const std::string& path) {
  const auto grids = read_vdb_grids(path);
  std::vector<std::string> names;
  for (const auto& g : *grids) names.push_back(g->getName());
  return names;
}

std::vector<VdbGridInfo> vdb_grid_info(const std::string& path) {
  const auto grids = read_vdb_grids(path);
  std::vector<VdbGridInfo> info;
  for (const auto& g : *grids)
    info.push_back({g->getName(), g->valueType(), openvdb::GridBase::gridClassToString(g->getGridClass()),
                    openvdb::GridBase::vecTypeToString(g->getVectorType())});
  return info;
}

GridRef read_vdb(const std::string& path, const std::string& name) {
  const auto grids = read_vdb_grids(path);
  openvdb::GridBase::Ptr base;
  std::string present;
  for (const auto& g : *grids) {
    present += (present.empty() ? "" : ", ") + ("'" + g->getName() + "'");
    if (!base && (name.empty() || g->getName() == name)) base = g;
  }
  if (!base) {
    throw Error("'" + path + "' has no grid named '" + name + "'" +
                (present.empty() ? std::string(" (it has no grids)") : " (it has " + present + ")"));
  }
  openvdb::Coord first;
  const Domain domain = domain_of(*base, first, path);
  auto fill = [&](auto& grid, int components, Vec3 background, auto put) {
    auto acc = grid.getConstAccessor();
    std::shared_ptr<GridData> data;
    SparseBricks bricks = sparse_layout(grid, domain, first);
    if (stores_sparse(Storage::Auto, int64_t(bricks.blocks), domain, components)) {
      // Only the bricks that meet a leaf (or straddle OpenVDB tiles of different values) are
      // read voxel by voxel; the others are one value each.
      data = read_sparse(bricks, domain, components, background, [&](int64_t i, int64_t j, int64_t k, float* out) {
        put(out, acc.getValue(first.offsetBy(int(i), int(j), int(k))));
      });
    } else {
      data = std::make_shared<GridData>(domain, components, background);
      float* out = data->mutable_data();
      for (int64_t k = 0; k < data->nz(); ++k)
        for (int64_t j = 0; j < data->ny(); ++j)
          for (int64_t i = 0; i < data->nx(); ++i)
            put(out + data->offset(i, j, k), acc.getValue(first.offsetBy(int(i), int(j), int(k))));
    }
    const auto periodic = grid.template getMetadata<openvdb::BoolMetadata>("felt_periodic");
    const auto extrapolate = grid.template getMetadata<openvdb::BoolMetadata>("felt_extrapolate");
    if (periodic && periodic->value()) data->set_outside(Outside::Periodic);
    else if (extrapolate && extrapolate->value()) data->set_outside(Outside::Extrapolate);
    return GridRef(data);
  };
  if (auto fg = openvdb::gridPtrCast<openvdb::FloatGrid>(base))
    return fill(*fg, 1, Vec3(fg->background()), [](float* o, float v) { o[0] = v; });
  if (auto vg = openvdb::gridPtrCast<openvdb::Vec3SGrid>(base))
    return fill(*vg, 3, Vec3(vg->background()[0], vg->background()[1], vg->background()[2]),
                [](float* o, const openvdb::Vec3s& v) {
                  o[0] = v[0];
                  o[1] = v[1];
                  o[2] = v[2];
                });
  if (auto dg = openvdb::gridPtrCast<openvdb::DoubleGrid>(base))
    return fill(*dg, 1, Vec3(float(dg->background())), [](float* o, double v) { o[0] = float(v); });
  throw Error("'" + path + "': grid '" + base->getName() + "' holds " + base->valueType() +
              " values; FELT reads float, double and vec3s grids");
}

}  // namespace felt
