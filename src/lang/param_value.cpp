// --set value parsing.
#include "lang/param_value.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace felt::lang {

bool parse_param_value(const Type& type, const std::string& text, Value& out, std::string& why) {
  char* end = nullptr;
  if (type.array) {
    why = "an array param cannot be set from the command line (Python's felt.run(params=...) can set it)";
    return false;
  }
  switch (type.kind) {
    case Kind::Int: {
      errno = 0;
      const long long v = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end || errno == ERANGE) {
        why = "not an integer";
        return false;
      }
      out = int64_t(v);
      return true;
    }
    case Kind::Float: {
      const float v = std::strtof(text.c_str(), &end);
      if (text.empty() || *end || !std::isfinite(v)) {
        why = "not a finite number";
        return false;
      }
      out = v;
      return true;
    }
    case Kind::Bool:
      if (text == "true" || text == "1") out = true;
      else if (text == "false" || text == "0") out = false;
      else {
        why = "not true or false";
        return false;
      }
      return true;
    case Kind::String: out = text; return true;
    case Kind::Vector: {
      float c[3];
      const char* p = text.c_str();
      for (int i = 0; i < 3; ++i) {
        while (*p == ' ' || *p == '(') ++p;
        c[i] = std::strtof(p, &end);
        if (end == p || !std::isfinite(c[i])) {
          why = "not three numbers x,y,z";
          return false;
        }
        p = end;
        while (*p == ' ' || *p == ')') ++p;
        if (i < 2 && *p++ != ',') {
          why = "not three numbers x,y,z";
          return false;
        }
      }
      if (*p) {
        why = "not three numbers x,y,z";
        return false;
      }
      out = Vec3(c[0], c[1], c[2]);
      return true;
    }
    case Kind::ScalarField:  // a constant field
    case Kind::VectorField: {
      Value plain;
      if (!parse_param_value(Type(type.kind == Kind::ScalarField ? Kind::Float : Kind::Vector), text, plain, why))
        return false;
      out = type.kind == Kind::ScalarField ? Field(plain.as_float()) : Field(plain.as_vector());
      return true;
    }
    default:
      why = "a " + type_name(type) +
            " param cannot be set from the command line (Python's felt.run(params=...) can set it)";
      return false;
  }
}

}  // namespace felt::lang
