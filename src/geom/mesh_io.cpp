// OBJ and PLY: the two mesh formats every DCC tool reads and writes.
#include "geom/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "util/atomic_file.h"
#include "util/error.h"
#include "util/input_file.h"
#include "util/memory_limit.h"

namespace felt {

namespace {

// NaN or infinite positions would give NaN areas and an all-outside level set.
bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool has_extension(const std::string& path, const char* ext) {
  const size_t n = std::strlen(ext);
  if (path.size() < n) return false;
  for (size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(path[path.size() - n + i])) != ext[i]) return false;
  return true;
}

[[noreturn]] void bad(const std::string& path, size_t line, const std::string& what) {
  throw Error(path + ":" + std::to_string(line) + ": " + what);
}

void add_polygon(Mesh& m, const std::vector<int64_t>& idx, const std::string& path, size_t line) {
  if (idx.size() < 3) bad(path, line, "a face needs at least 3 vertices");
  for (size_t i = 1; i + 1 < idx.size(); ++i)
    m.triangles.push_back({uint32_t(idx[0]), uint32_t(idx[i]), uint32_t(idx[i + 1])});
}

Mesh read_obj(const std::string& path, std::istream& in) {
  Mesh m;
  std::string line;
  size_t n = 0;
  std::vector<int64_t> idx;
  while (std::getline(in, line)) {
    ++n;
    std::istringstream s(line);
    std::string tag;
    if (!(s >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      double x, y, z;
      if (!(s >> x >> y >> z)) bad(path, n, "a vertex needs three numbers");
      const Vec3 v{float(x), float(y), float(z)};
      if (!finite(v))
        bad(path, n,
            "vertex " + std::to_string(m.vertices.size() + 1) + " has a coordinate that is not a finite float");
      m.vertices.push_back(v);
    } else if (tag == "f") {
      idx.clear();
      std::string item;
      while (s >> item) {
        // v, v/vt, v/vt/vn or v//vn; negative indices count from the end.
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(item.c_str(), &end, 10);
        if (end == item.c_str() || errno == ERANGE || (*end && *end != '/'))
          bad(path, n, "bad face index '" + item + "'");
        const int64_t k = v > 0 ? v - 1 : int64_t(m.vertices.size()) + v;
        if (v == 0 || k < 0 || k >= int64_t(m.vertices.size()))
          bad(path, n,
              "face index " + std::to_string(v) + " does not name one of the " + std::to_string(m.vertices.size()) +
                  " vertices defined so far");
        idx.push_back(k);
      }
      add_polygon(m, idx, path, n);
    }
    // vt, vn, o, g, s, usemtl, mtllib: not geometry we keep.
  }
  return m;
}

struct PlyProperty {
  std::string name, type, list_count_type;  // list_count_type set for list properties
};
struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> props;
};

size_t ply_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

double ply_binary_value(const std::string& t, const unsigned char* p) {
  auto get = [&](auto v) {
    std::memcpy(&v, p, sizeof v);
    return double(v);
  };
  if (t == "char" || t == "int8") return get(int8_t());
  if (t == "uchar" || t == "uint8") return get(uint8_t());
  if (t == "short" || t == "int16") return get(int16_t());
  if (t == "ushort" || t == "uint16") return get(uint16_t());
  if (t == "int" || t == "int32") return get(int32_t());
  if (t == "uint" || t == "uint32") return get(uint32_t());
  if (t == "float" || t == "float32") return get(float());
  return get(double());
}

Mesh read_ply(const std::string& path, std::istream& in) {
  std::string line;
  size_t n = 0;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) bad(path, 1, "not a PLY file (no 'ply' magic)");
  n = 1;
  std::string format;
  std::vector<PlyElement> elements;
  for (;;) {
    if (!std::getline(in, line)) bad(path, n, "the header has no end_header");
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "format") {
      s >> format;
      if (format != "ascii" && format != "binary_little_endian")
        bad(path, n, "unsupported PLY format '" + format + "' (ascii and binary_little_endian are read)");
    } else if (key == "element") {
      PlyElement e;
      long long count = -1;
      if (!(s >> e.name >> count) || count < 0 || count > 2000000000) bad(path, n, "bad element line");
      e.count = size_t(count);
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) bad(path, n, "property before any element");
      PlyProperty p;
      std::string t;
      s >> t;
      if (t == "list") {
        s >> p.list_count_type >> p.type >> p.name;
        if (!ply_size(p.list_count_type) || !ply_size(p.type)) bad(path, n, "bad list property types");
      } else {
        p.type = t;
        s >> p.name;
        if (!ply_size(p.type)) bad(path, n, "unknown property type '" + t + "'");
      }
      elements.back().props.push_back(p);
    } else if (key == "end_header") {
      break;
    }
  }
  if (format.empty()) bad(path, n, "the header has no format line");
  Mesh m;
  const bool binary = format == "binary_little_endian";
  auto read_value = [&](const std::string& type, const std::string& what, size_t index) {
    if (binary) {
      unsigned char buf[8];
      if (!in.read(reinterpret_cast<char*>(buf), std::streamsize(ply_size(type))))
        throw Error(path + ": file ends inside " + what + " " + std::to_string(index));
      return ply_binary_value(type, buf);
    }
    double v;
    if (!(in >> v)) throw Error(path + ": bad or missing number in " + what + " " + std::to_string(index));
    return v;
  };
  // Counts come from the header, so they are believed only as far as the file's bytes
  // can hold them: every property of an element takes at least one byte in binary and
  // two ("0 ") in ASCII.
  const std::streamoff body_start = in.tellg();
  in.seekg(0, std::ios::end);
  const double body_bytes = double(in.tellg() - body_start);
  in.seekg(body_start);
  double bytes_needed = 0;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex")
      for (const char* axis : {"x", "y", "z"})
        if (std::none_of(e.props.begin(), e.props.end(), [&](const PlyProperty& p) { return p.name == axis; }))
          throw Error(path + ": the vertex element has no property '" + axis + "'");
    for (const PlyProperty& p : e.props)
      bytes_needed +=
          double(e.count) * double(binary ? ply_size(p.list_count_type.empty() ? p.type : p.list_count_type) : 2);
  }
  if (bytes_needed > body_bytes + 1)
    throw Error(path + ": the header promises " + std::to_string(int64_t(bytes_needed)) +
                " bytes or more of elements, but " + std::to_string(int64_t(body_bytes)) +
                " follow it (a truncated file, or counts that are wrong)");
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    if (e.props.empty()) continue;  // nothing to read, however many the count says
    if (is_vertex) {
      check_allocation(double(e.count) * 16, "a mesh of " + std::to_string(e.count) + " vertices");
      m.vertices.reserve(e.count);
      for (const PlyProperty& p : e.props)
        if (p.list_count_type.empty() && p.name != "x" && p.name != "y" && p.name != "z")
          m.attributes[p.name].reserve(e.count);
    }
    for (size_t i = 0; i < e.count; ++i) {
      Vec3 v;
      for (const PlyProperty& p : e.props) {
        if (!p.list_count_type.empty()) {
          const double cnt = read_value(p.list_count_type, e.name, i);
          if (!(cnt >= 0 && cnt <= 1000))
            throw Error(path + ": bad list length in " + e.name + " " + std::to_string(i));
          std::vector<int64_t> idx;
          for (int k = 0; k < int(cnt); ++k) {
            const double x = read_value(p.type, e.name, i);
            if (!is_face) continue;  // lists of other elements are read past, not kept
            if (!(x >= 0 && x < double(m.vertices.size()))) {
              // Printed as read: a corrupt index may be far outside any integer type.
              char shown[32];
              std::snprintf(shown, sizeof shown, "%.17g", x);
              throw Error(path + ": face " + std::to_string(i) + " names vertex " + shown + " of " +
                          std::to_string(m.vertices.size()));
            }
            idx.push_back(int64_t(x));
          }
          if (is_face && (p.name == "vertex_indices" || p.name == "vertex_index")) {
            if (idx.size() < 3) throw Error(path + ": face " + std::to_string(i) + " has fewer than 3 vertices");
            for (size_t k = 1; k + 1 < idx.size(); ++k)
              m.triangles.push_back({uint32_t(idx[0]), uint32_t(idx[k]), uint32_t(idx[k + 1])});
          }
          continue;
        }
        const double x = read_value(p.type, e.name, i);
        if (!is_vertex) continue;
        if (p.name == "x") v.x = float(x);
        else if (p.name == "y") v.y = float(x);
        else if (p.name == "z") v.z = float(x);
        else m.attributes[p.name].push_back(float(x));
      }
      if (is_vertex && !finite(v))
        throw Error(path + ": vertex " + std::to_string(i) + " has a coordinate that is not a finite float");
      if (is_vertex) m.vertices.push_back(v);
    }
  }
  return m;
}

}  // namespace

Mesh read_mesh(const std::string& path) {
  require_readable(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path + "': " + std::strerror(errno));
  if (has_extension(path, ".obj")) return read_obj(path, in);
  if (has_extension(path, ".ply")) return read_ply(path, in);
  throw Error("cannot read '" + path + "': shapes are read from .obj or .ply files");
}

void write_mesh(const std::string& path, const Mesh& m) {
  const bool obj = has_extension(path, ".obj");
  if (!obj && !has_extension(path, ".ply"))
    throw Error("cannot write '" + path + "': shapes are written as .obj or .ply");
  write_atomically(path, [&](const std::string& temp) {
    std::ofstream out(temp, std::ios::binary);
    if (!out) throw Error("cannot write '" + path + "': " + std::strerror(errno));
    if (obj) {
      out << "# written by felt\n";
      char buf[96];
      for (const Vec3& v : m.vertices) {
        std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", double(v.x), double(v.y), double(v.z));
        out << buf;
      }
      // Texture coordinates from attributes u and v, one per vertex (so vt i is vertex i's).
      const auto u = m.attributes.find("u"), v = m.attributes.find("v");
      const bool uv = u != m.attributes.end() && v != m.attributes.end();
      if (uv)
        for (size_t i = 0; i < m.vertices.size(); ++i) {
          std::snprintf(buf, sizeof buf, "vt %.9g %.9g\n", double(u->second[i]), double(v->second[i]));
          out << buf;
        }
      for (const auto& t : m.triangles) {
        if (uv)
          out << "f " << t[0] + 1 << '/' << t[0] + 1 << ' ' << t[1] + 1 << '/' << t[1] + 1 << ' ' << t[2] + 1 << '/'
              << t[2] + 1 << '\n';
        else out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
      }
    } else {
      out << "ply\nformat binary_little_endian 1.0\ncomment written by felt\nelement vertex " << m.vertices.size()
          << "\nproperty float x\nproperty float y\nproperty float z\n";
      for (const auto& [name, values] : m.attributes) out << "property float " << name << "\n";
      out << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
      for (size_t i = 0; i < m.vertices.size(); ++i) {
        out.write(reinterpret_cast<const char*>(&m.vertices[i]), 3 * sizeof(float));
        for (const auto& [name, values] : m.attributes) {
          const float a = i < values.size() ? values[i] : 0.0f;
          out.write(reinterpret_cast<const char*>(&a), sizeof a);
        }
      }
      for (const auto& t : m.triangles) {
        const unsigned char three = 3;
        out.write(reinterpret_cast<const char*>(&three), 1);
        const int32_t idx[3] = {int32_t(t[0]), int32_t(t[1]), int32_t(t[2])};
        out.write(reinterpret_cast<const char*>(idx), sizeof idx);
      }
    }
    out.flush();
    if (!out) throw Error("cannot write '" + path + "': write failed");
  });
}

}  // namespace felt
