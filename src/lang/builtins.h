// The builtin registry: every builtin once, with its signatures, named optional
// arguments and defaults, a one-line doc and its implementation.
#pragma once

#include <functional>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "lang/types.h"
#include "lang/value.h"

namespace felt::lang {

struct Param {
  std::string name;
  Type type;
  bool has_default = false;
  Value default_value;
};

// Command-line overrides of render settings (felt run --width --height --step -o).
struct RenderOverrides {
  int width = 0, height = 0;
  float step = 0;
  std::string output;
  int frame = -1;  // fills %04d in output names when set
  std::string suffix;  // inserted before the extension of every file written (wedges)
};

// What an implementation receives: arguments already converted to the parameter types,
// in parameter order (defaults filled in).
struct CallArgs {
  std::vector<Value> values;
  std::ostream* out = nullptr;  // print's destination
  const RenderOverrides* render = nullptr;

  const Value& operator[](size_t i) const { return values[i]; }
  float f(size_t i) const { return values[i].as_float(); }
  int64_t i(size_t k) const { return values[k].as_int(); }
  const Field& field(size_t i) const { return values[i].as_field(); }
  const Vec3& vec(size_t i) const { return values[i].as_vector(); }
  const std::string& str(size_t i) const { return values[i].as_string(); }
  // Where a file a script names is written: with the wedge suffix (if any) inserted
  // before its extension, so each run of a wedge keeps its own images, meshes and grids.
  std::string output_path(const std::string& path) const;
};

struct Overload {
  std::vector<Param> params;
  Type result;
  std::function<Value(const CallArgs&)> impl;
  bool variadic = false;  // print: any number of arguments of any type
  std::string signature(const std::string& name) const;
};

struct Builtin {
  std::string name;
  std::string doc;
  std::string details;  // longer help text for `felt help NAME`
  std::vector<Overload> overloads;
};

class Registry {
 public:
  const Builtin* find(const std::string& name) const;
  const std::map<std::string, Builtin>& all() const { return builtins_; }
  Builtin& add(const std::string& name, const std::string& doc);

 private:
  std::map<std::string, Builtin> builtins_;
};

const Registry& builtins();

// Registration helpers for builtins defined in other files.
Param param(const std::string& name, Type t);
Param optional_param(const std::string& name, Type t, Value def);
void add_overload(Builtin& b, std::vector<Param> params, Type result, std::function<Value(const CallArgs&)> impl);
void register_render_builtins(Registry& r);  // builtins_render.cpp
void register_shape_builtins(Registry& r);   // builtins_shape.cpp

// Converts a value of type `from` to `to` along the promotion ladder (int -> float ->
// scalarfield, vector -> vectorfield, matrix -> matrixfield).
Value convert(const Value& v, const Type& from, const Type& to);

// print's formatting: floats as the shortest decimal that reads back as the same
// float32, vectors as (x, y, z), matrices as
// ((a, b, c), (d, e, f), (g, h, i)), arrays as [a, b].
std::string format_value(const Value& v, const Type& t);

}  // namespace felt::lang
