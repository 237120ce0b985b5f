// The three kinds of field value: scalar, vector (3), matrix (3x3).
#pragma once

#include <string>

namespace felt {

enum class FieldType : unsigned char { Scalar, Vector, Matrix };

constexpr int component_count(FieldType t) {
  switch (t) {
    case FieldType::Scalar: return 1;
    case FieldType::Vector: return 3;
    case FieldType::Matrix: return 9;
  }
  return 0;
}

// The names scripts use: "scalarfield", "vectorfield", "matrixfield".
const char* field_type_name(FieldType t);

}  // namespace felt
