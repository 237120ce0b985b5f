// Static types of FELT values.
#pragma once

#include <string>

namespace felt::lang {

enum class Kind {
  Void,
  Int,
  Float,
  Bool,
  String,
  Vector,
  Matrix,
  ScalarField,
  VectorField,
  MatrixField,
  Domain,
  ScalarCache,
  VectorCache,
  Camera,
  Light,
  Shape,
  Particles,
  Error,  // Error: already reported; suppresses cascades
};

struct Type {
  Kind kind = Kind::Void;
  bool array = false;

  constexpr Type() = default;
  constexpr Type(Kind k, bool a = false) : kind(k), array(a) {}  // NOLINT
  bool operator==(const Type&) const = default;
  Type element() const { return Type(kind); }
  bool is_error() const { return kind == Kind::Error; }
};

// "float", "scalarfield[]", ...
std::string type_name(const Type& t);

// Parses a type keyword (colorfield is vectorfield); false if `name` is not a type.
bool parse_type_name(const std::string& name, Kind& out);

// Scalar-like kinds rank Int < Float < ScalarField; vectors Vector < VectorField;
// matrices Matrix < MatrixField. A value converts implicitly up its ladder.
bool is_scalar_like(Kind k);
bool is_vector_like(Kind k);
bool is_matrix_like(Kind k);
bool is_field(Kind k);
bool is_number(Kind k);  // Int or Float
// Cost of converting `from` to `to` (0 exact, >0 promotion), or -1 if impossible.
int conversion_cost(const Type& from, const Type& to);

}  // namespace felt::lang
