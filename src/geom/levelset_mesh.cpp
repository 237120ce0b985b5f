// OpenVDB's meshToLevelSet and volumeToMesh, with FELT's sign convention.
#include "geom/levelset_mesh.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "grid/cache.h"
#include "grid/vdb_bricks.h"
#include "grid/vdb_transform.h"
#include "util/error.h"
#include "util/memory_limit.h"

namespace felt {

namespace {

void init_vdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::math::Transform::Ptr transform_of(const Domain& d) {
  return openvdb::math::Transform::createLinearTransform(index_to_world_matrix(d));
}

// What OpenVDB's mesh-to-volume conversion holds at once: about 12 bytes per voxel of
// the band (distance, closest-triangle index, and their trees), over the lesser of the
// band around the mesh's bounds and the shell the band makes around its surface.
double narrow_band_bytes(const Mesh& mesh, float h, float band) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const Vec3& v : mesh.vertices)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], double(v[a]));
      hi[a] = std::max(hi[a], double(v[a]));
    }
  double box = 1, area = 0;
  for (int a = 0; a < 3; ++a) box *= (hi[a] - lo[a]) / double(h) + 2.0 * double(band) + 1;
  for (const auto& t : mesh.triangles) {
    const Vec3 &p = mesh.vertices[t[0]], &q = mesh.vertices[t[1]], &r = mesh.vertices[t[2]];
    double e1[3], e2[3];
    for (int a = 0; a < 3; ++a) {
      e1[a] = double(q[a]) - double(p[a]);
      e2[a] = double(r[a]) - double(p[a]);
    }
    const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                 cz = e1[0] * e2[1] - e1[1] * e2[0];
    area += 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
  }
  const double shell = (area / (double(h) * double(h)) + 1) * (2.0 * double(band) + 1);
  return 12.0 * std::min(box, shell);
}

}  // namespace

GridRef mesh_to_levelset(const Mesh& mesh, const Domain& domain, float bandwidth) {
  init_vdb();
  // OpenVDB level sets have cubic voxels: build one at the domain's finest cell size,
  // oriented with the domain, then sample it at the domain's cell centres.
  const Vec3 cells = domain.cell_size();
  const float h = std::min({cells.x, cells.y, cells.z});
  if (!(bandwidth >= 1 && bandwidth <= 1000)) throw Error("meshlevelset bandwidth must be between 1 and 1000 cells");
  if (mesh.triangles.empty()) throw Error("meshlevelset: the shape has no triangles");
  // Only distances the domain can read are needed: none of its cells is farther from the
  // surface than from one vertex plus the domain's half diagonal, so a band wider than
  // that adds voxels no cell reads.
  const Vec3 centre = domain.to_world(0.5f * domain.lengths());
  double nearest = INFINITY;
  for (const Vec3& v : mesh.vertices) nearest = std::min(nearest, double(length(v - centre)));
  const double reach = nearest + 0.5 * double(length(domain.lengths()));
  const float band = float(std::min(double(bandwidth), std::ceil(reach / double(h)) + 2));
  check_allocation(narrow_band_bytes(mesh, h, band),
                   "meshlevelset's narrow band of " + std::to_string(int(band)) + " cells");
  std::vector<openvdb::Vec3s> points;
  points.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) points.emplace_back(v.x, v.y, v.z);
  std::vector<openvdb::Vec3I> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  const Domain cubic(domain.origin(), domain.lengths(), domain.orientation(), Vec3(h, h, h));
  const bool same = cubic.cells() == domain.cells();
  auto xform = transform_of(same ? domain : cubic);
  openvdb::FloatGrid::Ptr vdb = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, points, tris, band);
  const float outside = -bandwidth * h;
  auto acc = vdb->getConstAccessor();
  if (same) {
    // On the tree's own voxels the band maps to bricks: sparse where the band is a small
    // part of the domain (the cache rule), without a dense pass.
    SparseBricks bricks = sparse_layout(*vdb, domain, openvdb::Coord(0, 0, 0));
    if (stores_sparse(Storage::Auto, int64_t(bricks.blocks), domain, 1))
      return read_sparse(bricks, domain, 1, Vec3(outside), [&](int64_t i, int64_t j, int64_t k, float* o) {
        o[0] = -acc.getValue(openvdb::Coord(int(i), int(j), int(k)));
      });
  }
  auto grid = std::make_shared<GridData>(domain, 1, outside);
  float* out = grid->mutable_data();
  for (int64_t k = 0; k < grid->nz(); ++k)
    for (int64_t j = 0; j < grid->ny(); ++j)
      for (int64_t i = 0; i < grid->nx(); ++i) {
        float v;
        if (same) {
          v = acc.getValue(openvdb::Coord(int(i), int(j), int(k)));
        } else {
          const Vec3 p = domain.cell_center(i, j, k);
          v = openvdb::tools::BoxSampler::sample(acc, xform->worldToIndex(openvdb::Vec3d(p.x, p.y, p.z)));
        }
        out[grid->offset(i, j, k)] = -v;
      }
  return grid;
}

Mesh levelset_to_mesh(const Field& levelset, const Domain& domain) {
  init_vdb();
  if (!levelset.valid() || levelset.type() != FieldType::Scalar) throw Error("ls2shape needs a scalarfield level set");
  const GridRef g = sample_to_grid(levelset, domain);
  auto vdb = openvdb::FloatGrid::create(0.0f);
  vdb->setTransform(transform_of(domain));
  {
    // A NaN sample has no side of the surface: the mesh around it would be arbitrary (an
    // all-NaN level set gave an empty shape without a word), so it is an error naming it.
    auto acc = vdb->getAccessor();
    int64_t nan_samples = 0, first[3] = {0, 0, 0};
    for (int64_t k = 0; k < g->nz(); ++k)
      for (int64_t j = 0; j < g->ny(); ++j)
        for (int64_t i = 0; i < g->nx(); ++i) {
          const float v = g->at(i, j, k);
          if (std::isnan(v) && nan_samples++ == 0) first[0] = i, first[1] = j, first[2] = k;
          acc.setValue(openvdb::Coord(int(i), int(j), int(k)), -v);
        }
    if (nan_samples > 0) {
      const Vec3 p = g->domain().cell_center(first[0], first[1], first[2]);
      char at[96];
      std::snprintf(at, sizeof at, "(%g, %g, %g)", double(p.x), double(p.y), double(p.z));
      throw Error("ls2shape: the level set is NaN at " + std::to_string(nan_samples) + " of its " +
                  std::to_string(g->nx() * g->ny() * g->nz()) + " samples, the first at " + at +
                  ": a NaN sample has no side of the surface");
    }
  }
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*vdb, points, tris, quads, 0.0, 0.0);
  Mesh m;
  m.vertices.reserve(points.size());
  for (const auto& p : points) m.vertices.push_back(Vec3(p.x(), p.y(), p.z()));
  // On a negative-inside grid volumeToMesh winds faces counter-clockwise seen from
  // outside, as FELT meshes are (positive volume; tested).
  for (const auto& t : tris) m.triangles.push_back({t[0], t[1], t[2]});
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

}  // namespace felt
