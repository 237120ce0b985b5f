// Type names and implicit conversions.
#include "lang/types.h"

#include <unordered_map>

namespace felt::lang {

std::string type_name(const Type& t) {
  const char* n = "?";
  switch (t.kind) {
    case Kind::Void: n = "void"; break;
    case Kind::Int: n = "int"; break;
    case Kind::Float: n = "float"; break;
    case Kind::Bool: n = "bool"; break;
    case Kind::String: n = "string"; break;
    case Kind::Vector: n = "vector"; break;
    case Kind::Matrix: n = "matrix"; break;
    case Kind::ScalarField: n = "scalarfield"; break;
    case Kind::VectorField: n = "vectorfield"; break;
    case Kind::MatrixField: n = "matrixfield"; break;
    case Kind::Domain: n = "domain"; break;
    case Kind::ScalarCache: n = "scalarcache"; break;
    case Kind::VectorCache: n = "vectorcache"; break;
    case Kind::Camera: n = "camera"; break;
    case Kind::Light: n = "light"; break;
    case Kind::Shape: n = "shape"; break;
    case Kind::Particles: n = "particles"; break;
    case Kind::Error: n = "<error>"; break;
  }
  return std::string(n) + (t.array ? "[]" : "");
}

bool parse_type_name(const std::string& name, Kind& out) {
  static const std::unordered_map<std::string, Kind> names = {{"int", Kind::Int},
                                                              {"float", Kind::Float},
                                                              {"bool", Kind::Bool},
                                                              {"string", Kind::String},
                                                              {"vector", Kind::Vector},
                                                              {"matrix", Kind::Matrix},
                                                              {"scalarfield", Kind::ScalarField},
                                                              {"vectorfield", Kind::VectorField},
                                                              {"colorfield", Kind::VectorField},
                                                              {"matrixfield", Kind::MatrixField},
                                                              {"domain", Kind::Domain},
                                                              {"scalarcache", Kind::ScalarCache},
                                                              {"vectorcache", Kind::VectorCache},
                                                              {"camera", Kind::Camera},
                                                              {"light", Kind::Light},
                                                              {"shape", Kind::Shape},
                                                              {"particles", Kind::Particles},
                                                              {"void", Kind::Void}};
  auto it = names.find(name);
  if (it == names.end()) return false;
  out = it->second;
  return true;
}

bool is_scalar_like(Kind k) { return k == Kind::Int || k == Kind::Float || k == Kind::ScalarField; }
bool is_vector_like(Kind k) { return k == Kind::Vector || k == Kind::VectorField; }
bool is_matrix_like(Kind k) { return k == Kind::Matrix || k == Kind::MatrixField; }
bool is_field(Kind k) { return k == Kind::ScalarField || k == Kind::VectorField || k == Kind::MatrixField; }
bool is_number(Kind k) { return k == Kind::Int || k == Kind::Float; }

int conversion_cost(const Type& from, const Type& to) {
  if (from.kind == Kind::Error || to.kind == Kind::Error) return 0;
  if (from.array != to.array) return -1;
  if (from.kind == to.kind) return 0;
  if (from.array) return -1;  // no element-wise promotion of arrays
  auto rank = [](Kind k) {
    switch (k) {
      case Kind::Int: return 0;
      case Kind::Float: return 1;
      case Kind::ScalarField: return 2;
      case Kind::Vector: return 1;
      case Kind::VectorField: return 2;
      case Kind::Matrix: return 1;
      case Kind::MatrixField: return 2;
      default: return -1;
    }
  };
  const bool same_ladder = (is_scalar_like(from.kind) && is_scalar_like(to.kind)) ||
                           (is_vector_like(from.kind) && is_vector_like(to.kind)) ||
                           (is_matrix_like(from.kind) && is_matrix_like(to.kind));
  if (!same_ladder) return -1;
  const int d = rank(to.kind) - rank(from.kind);
  return d > 0 ? d : -1;
}

}  // namespace felt::lang
