// OpenVDB's meshToLevelSet and volumeToMesh, with FELT's sign convention.
#include "geom/levelset_mesh.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cmath>
#include <mutex>

#include "grid/cache.h"
#include "grid/vdb_transform.h"
#include "util/error.h"

namespace felt {

namespace {

void init_vdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}


openvdb::math::Transform::Ptr transform_of(const Domain& d) {
  return openvdb::math::Transform::createLinearTransform(index_to_world_matrix(d));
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
  std::vector<openvdb::Vec3s> points;
  points.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) points.emplace_back(v.x, v.y, v.z);
  std::vector<openvdb::Vec3I> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  const Domain cubic(domain.origin(), domain.lengths(), domain.orientation(), Vec3(h, h, h));
  const bool same = cubic.cells() == domain.cells();
  auto xform = transform_of(same ? domain : cubic);
  openvdb::FloatGrid::Ptr vdb = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, points, tris, bandwidth);
  const float outside = -bandwidth * h;
  auto grid = std::make_shared<GridData>(domain, 1, outside);
  auto acc = vdb->getConstAccessor();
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
    auto acc = vdb->getAccessor();
    for (int64_t k = 0; k < g->nz(); ++k)
      for (int64_t j = 0; j < g->ny(); ++j)
        for (int64_t i = 0; i < g->nx(); ++i) acc.setValue(openvdb::Coord(int(i), int(j), int(k)), -g->at(i, j, k));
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
