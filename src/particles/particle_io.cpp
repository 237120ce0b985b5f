// Particle files: .ply through the mesh reader and writer, .vdb point grids through
// OpenVDB's points module.
#include "particles/particle_io.h"

#include <openvdb/points/PointAttribute.h>
#include <openvdb/points/PointConversion.h>
#include <openvdb/points/PointCount.h>
#include <openvdb/tools/PointIndexGrid.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <numeric>

#include "geom/mesh.h"
#include "geom/mesh_io.h"
#include "grid/vdb_file.h"
#include "util/error.h"
#include "util/input_file.h"
#include "util/isolated.h"
#include "util/memory_limit.h"

namespace felt {

namespace {

bool has_extension(const std::string& path, const std::string& ext) {
  if (path.size() < ext.size()) return false;
  for (size_t i = 0; i < ext.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(path[path.size() - ext.size() + i])) != ext[i]) return false;
  return true;
}

// Houdini's point attribute names and FELT's.
constexpr std::pair<const char*, const char*> kHoudiniNames[] = {
    {"radius", "pscale"}, {"velocity", "v"}, {"color", "Cd"}};
constexpr const char* kOrder = "felt_order";  // the particles' order, which a point grid's voxels do not keep

std::string to_houdini(const std::string& n) {
  for (const auto& [felt, houdini] : kHoudiniNames)
    if (n == felt) return houdini;
  return n;
}
std::string from_houdini(const std::string& n) {
  for (const auto& [felt, houdini] : kHoudiniNames)
    if (n == houdini) return felt;
  return n;
}

// ---- .ply ----

ParticleSet read_ply_particles(const std::string& path) {
  Mesh m = read_mesh(path);
  ParticleSet p;
  p.positions = std::move(m.vertices);
  // Vector attributes from their components' properties.
  const std::pair<std::string, std::array<std::string, 3>> conventional[] = {{"N", {"nx", "ny", "nz"}},
                                                                             {"color", {"red", "green", "blue"}}};
  auto take = [&](const std::string& name, const std::array<std::string, 3>& parts) {
    for (const std::string& c : parts)
      if (!m.attributes.count(c)) return;
    std::vector<Vec3> v(p.count());
    for (int a = 0; a < 3; ++a) {
      const std::vector<float>& c = m.attributes[parts[size_t(a)]];
      for (size_t i = 0; i < v.size(); ++i) v[i][a] = c[i];
      m.attributes.erase(parts[size_t(a)]);
    }
    p.vectors[name] = std::move(v);
  };
  for (const auto& [name, parts] : conventional) take(name, parts);
  std::vector<std::string> stems;
  for (const auto& [name, values] : m.attributes)
    if (name.size() > 2 && name.compare(name.size() - 2, 2, "_x") == 0)
      stems.push_back(name.substr(0, name.size() - 2));
  for (const std::string& s : stems) take(s, {s + "_x", s + "_y", s + "_z"});
  for (auto& [name, values] : m.attributes) p.scalars[name] = std::move(values);
  p.validate();
  return p;
}

void write_ply_particles(const std::string& path, const ParticleSet& p) {
  Mesh m;
  m.vertices = p.positions;
  for (const auto& [name, values] : p.scalars) m.attributes[name] = values;
  for (const auto& [name, values] : p.vectors) {
    const char* axes[] = {"_x", "_y", "_z"};
    for (int a = 0; a < 3; ++a) {
      std::vector<float>& c = m.attributes[name + axes[a]];
      c.resize(values.size());
      for (size_t i = 0; i < values.size(); ++i) c[i] = values[i][a];
    }
  }
  write_mesh(path, m);
}

// ---- .vdb ----

using openvdb::points::PointDataGrid;

template <class T>
void append(PointDataGrid& grid, const openvdb::tools::PointIndexGrid& index, const std::string& name,
            const std::vector<T>& values) {
  openvdb::points::appendAttribute<T>(grid.tree(), name);
  const openvdb::points::PointAttributeVector<T> wrapper(values);
  openvdb::points::populateAttribute<openvdb::points::PointDataTree, openvdb::tools::PointIndexTree,
                                     openvdb::points::PointAttributeVector<T>>(grid.tree(), index.tree(), name,
                                                                               wrapper);
}

void write_vdb_particles(const std::string& path, const ParticleSet& p, const std::string& grid_name) {
  p.validate();
  init_vdb();
  std::vector<openvdb::Vec3R> positions(p.count());
  for (size_t i = 0; i < p.count(); ++i)
    positions[i] = openvdb::Vec3R(p.positions[i].x, p.positions[i].y, p.positions[i].z);
  const openvdb::points::PointAttributeVector<openvdb::Vec3R> wrapper(positions);
  const float voxel = p.count() > 1 ? openvdb::points::computeVoxelSize(wrapper, 8) : 1.0f;
  const auto transform = openvdb::math::Transform::createLinearTransform(voxel);
  const auto index = openvdb::tools::createPointIndexGrid<openvdb::tools::PointIndexGrid>(wrapper, *transform);
  PointDataGrid::Ptr grid =
      openvdb::points::createPointDataGrid<openvdb::points::NullCodec, PointDataGrid>(*index, wrapper, *transform);
  std::vector<int32_t> order(p.count());
  std::iota(order.begin(), order.end(), 0);
  append(*grid, *index, kOrder, order);
  for (const auto& [name, values] : p.scalars) append(*grid, *index, to_houdini(name), values);
  for (const auto& [name, values] : p.vectors) {
    std::vector<openvdb::Vec3s> v(values.size());
    for (size_t i = 0; i < v.size(); ++i) v[i] = openvdb::Vec3s(values[i].x, values[i].y, values[i].z);
    append(*grid, *index, to_houdini(name), v);
  }
  grid->setName(grid_name.empty() ? "points" : grid_name);
  write_vdb_grids(path, {grid});
}

ParticleSet read_vdb_particles_here(const std::string& path, const std::string& grid_name) {
  const auto grids = read_vdb_grids(path);
  PointDataGrid::Ptr grid;
  std::string present;
  for (const auto& g : *grids) {
    present += (present.empty() ? "" : ", ") + ("'" + g->getName() + "' (" + g->type() + ")");
    if (!grid && (grid_name.empty() || g->getName() == grid_name)) grid = openvdb::gridPtrCast<PointDataGrid>(g);
  }
  if (!grid)
    throw Error("'" + path + "' has no point grid" +
                (grid_name.empty() ? std::string() : " named '" + grid_name + "'") +
                (present.empty() ? std::string(" (it has no grids)") : " (it has " + present + ")"));
  try {
    const uint64_t n = openvdb::points::pointCount(grid->tree());
    check_allocation(double(n) * 16, "the " + std::to_string(n) + " points of '" + path + "'");
    ParticleSet p;
    p.positions.reserve(n);
    std::vector<int64_t> order;
    auto leaf = grid->tree().cbeginLeaf();
    if (!leaf) return p;
    const auto& descriptor = leaf->attributeSet().descriptor();
    if (descriptor.find("P") == openvdb::points::AttributeSet::INVALID_POS)
      throw Error("'" + path + "': point grid '" + grid->getName() + "' has no positions (P)");
    // Attribute names and kinds from the descriptor: float-valued arrays (any codec) and
    // integers are scalars, vec3 floats vectors; strings and groups are not read.
    std::vector<std::pair<std::string, int>> wanted;  // 1 scalar float, 2 scalar int32, 3 vector, 4 int64
    for (const auto& [name, pos] : descriptor.map())
      if (pos >= descriptor.size())
        throw Error("cannot read the points of '" + path + "': it is corrupt (attribute '" + name + "' has no type)");
    for (const auto& [name, pos] : descriptor.map()) {
      if (name == "P") continue;
      const std::string type = descriptor.valueType(pos);
      const int kind = type == "float" || type == "half" ? 1
                       : type == "int32"                 ? 2
                       : type == "vec3s"                 ? 3
                       : type == "int64"                 ? 4
                                                         : 0;
      if (kind) wanted.emplace_back(name, kind);
    }
    std::vector<std::vector<float>> scalars(wanted.size());
    std::vector<std::vector<Vec3>> vectors(wanted.size());
    auto corrupt = [&](const std::string& what) {
      return Error("cannot read the points of '" + path + "': it is corrupt (" + what + ")");
    };
    for (; leaf; ++leaf) {
      if (leaf->attributeSet().descriptor().map() != descriptor.map() ||
          leaf->attributeSet().size() != leaf->attributeSet().descriptor().size())
        throw corrupt("the leaves of point grid '" + grid->getName() + "' carry different attributes");
      for (const auto& [name, pos] : descriptor.map())
        if (pos >= leaf->attributeSet().size()) throw corrupt("attribute '" + name + "' has no array");
      // A leaf's voxels index its arrays through running offsets, which OpenVDB trusts:
      // they must rise and end within every array (a uniform array holds one value).
      openvdb::Index64 previous = 0;
      for (openvdb::Index v = 0; v < PointDataGrid::TreeType::LeafNodeType::SIZE; ++v) {
        const openvdb::Index64 end = leaf->getValue(v);
        if (end < previous) throw corrupt("a leaf's point offsets decrease");
        previous = end;
      }
      for (size_t a = 0; a < leaf->attributeSet().size(); ++a) {
        const auto* array = leaf->attributeSet().getConst(a);
        if (!array || (!array->isUniform() && (array->stride() != 1 || array->size() < previous)))
          throw corrupt("a leaf's attribute arrays are shorter than its points");
      }
      if (leaf->constAttributeArray("P").isUniform()) throw corrupt("a leaf's positions are one value");
      const openvdb::points::AttributeHandle<openvdb::Vec3f> P(leaf->constAttributeArray("P"));
      for (auto it = leaf->beginIndexOn(); it; ++it) {
        const openvdb::Vec3d w = grid->transform().indexToWorld(P.get(*it) + it.getCoord().asVec3d());
        p.positions.emplace_back(float(w.x()), float(w.y()), float(w.z()));
      }
      for (size_t a = 0; a < wanted.size(); ++a) {
        const auto& array = leaf->constAttributeArray(wanted[a].first);
        auto each = [&](auto handle, auto put) {
          for (auto it = leaf->beginIndexOn(); it; ++it) put(handle.get(array.isUniform() ? 0 : *it));
        };
        switch (wanted[a].second) {
          case 1:
            each(openvdb::points::AttributeHandle<float>(array), [&](float v) { scalars[a].push_back(v); });
            break;
          case 2:
            each(openvdb::points::AttributeHandle<int32_t>(array), [&](int32_t v) {
              if (wanted[a].first == kOrder) order.push_back(v);
              else scalars[a].push_back(float(v));
            });
            break;
          case 4:
            each(openvdb::points::AttributeHandle<int64_t>(array), [&](int64_t v) { scalars[a].push_back(float(v)); });
            break;
          default:
            each(openvdb::points::AttributeHandle<openvdb::Vec3f>(array),
                 [&](const openvdb::Vec3f& v) { vectors[a].emplace_back(v.x(), v.y(), v.z()); });
        }
      }
    }
    for (size_t a = 0; a < wanted.size(); ++a) {
      if (wanted[a].first == kOrder) continue;
      if (wanted[a].second == 3) p.vectors[from_houdini(wanted[a].first)] = std::move(vectors[a]);
      else p.scalars[from_houdini(wanted[a].first)] = std::move(scalars[a]);
    }
    // FELT's own files give the particles back in the order they were written.
    if (order.size() == p.count()) {
      std::vector<int64_t> at(p.count(), -1);
      for (size_t i = 0; i < order.size(); ++i) {
        if (order[i] < 0 || size_t(order[i]) >= at.size() || at[size_t(order[i])] >= 0) {
          at.clear();
          break;  // not a permutation: keep the grid's order
        }
        at[size_t(order[i])] = int64_t(i);
      }
      if (!at.empty()) {
        auto permute = [&](auto& v) {
          auto copy = v;
          for (size_t i = 0; i < at.size(); ++i) v[i] = copy[size_t(at[i])];
        };
        permute(p.positions);
        for (auto& [name, v] : p.scalars) permute(v);
        for (auto& [name, v] : p.vectors) permute(v);
      }
    }
    p.validate();
    return p;
  } catch (const openvdb::Exception& e) {
    throw Error("cannot read the points of '" + path + "': " + e.what());
  } catch (const std::bad_alloc&) {
    throw Error("cannot read the points of '" + path + "': it is corrupt (it asks for more memory than there is)");
  }
}

// A particle set as bytes and back, to carry it out of the reading process.
template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void put_vector(std::string& out, const std::vector<T>& v) {
  put(out, uint64_t(v.size()));
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
void put_string(std::string& out, const std::string& s) {
  put(out, uint64_t(s.size()));
  out += s;
}

std::string encode(const ParticleSet& p) {
  std::string out;
  put_vector(out, p.positions);
  put(out, uint64_t(p.scalars.size()));
  for (const auto& [n, v] : p.scalars) put_string(out, n), put_vector(out, v);
  put(out, uint64_t(p.vectors.size()));
  for (const auto& [n, v] : p.vectors) put_string(out, n), put_vector(out, v);
  return out;
}

// Reads what encode() wrote, in the parent, from the child's pipe: a child that died
// part way leaves a short message, which is an error about the file, never a crash.
class Decoder {
 public:
  explicit Decoder(const std::string& bytes) : s_(bytes) {}
  template <class T>
  T get() {
    T v;
    need(1, sizeof v);
    std::memcpy(&v, s_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  template <class T>
  std::vector<T> get_vector() {
    const uint64_t n = get<uint64_t>();
    need(n, sizeof(T));
    std::vector<T> v(n);
    std::memcpy(v.data(), s_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
    return v;
  }
  std::string get_string() {
    const uint64_t n = get<uint64_t>();
    need(n, 1);
    std::string v = s_.substr(at_, n);
    at_ += n;
    return v;
  }

 private:
  void need(uint64_t count, size_t size) const {
    if (count > (s_.size() - at_) / size) throw Error("the points reader returned a truncated message");
  }
  const std::string& s_;
  size_t at_ = 0;
};

ParticleSet decode(const std::string& bytes) {
  Decoder d(bytes);
  ParticleSet p;
  p.positions = d.get_vector<Vec3>();
  for (uint64_t i = 0, n = d.get<uint64_t>(); i < n; ++i) {
    std::string name = d.get_string();
    p.scalars[name] = d.get_vector<float>();
  }
  for (uint64_t i = 0, n = d.get<uint64_t>(); i < n; ++i) {
    std::string name = d.get_string();
    p.vectors[name] = d.get_vector<Vec3>();
  }
  return p;
}

// OpenVDB 10 trusts the page sizes of a point grid's attribute streams (and Debian's
// build asserts on them): a damaged file can abort the reader or overrun its buffers.
// So point grids are read in a child process; its death is this file's error message.
ParticleSet read_vdb_particles(const std::string& path, const std::string& grid_name) {
  require_readable(path);
  return decode(run_isolated("cannot read the points of '" + path + "'",
                             [&] { return encode(read_vdb_particles_here(path, grid_name)); }));
}

}  // namespace

ParticleSet read_particles(const std::string& path, const std::string& grid) {
  if (has_extension(path, ".ply")) return read_ply_particles(path);
  if (has_extension(path, ".vdb")) return read_vdb_particles(path, grid);
  throw Error("cannot read '" + path + "': particles are read from .ply or .vdb files");
}

void write_particles(const std::string& path, const ParticleSet& particles, const std::string& grid) {
  if (has_extension(path, ".ply")) return write_ply_particles(path, particles);
  if (has_extension(path, ".vdb")) return write_vdb_particles(path, particles, grid);
  throw Error("cannot write '" + path + "': particles are written as .ply or .vdb");
}

}  // namespace felt
