// The builtin registry: every builtin once, with its signatures, named optional
// arguments and defaults, a one-line doc and its implementation.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "lang/types.h"
#include "lang/value.h"

namespace felt::lang {

struct Param {
  std::string name;
  Type type;
  bool has_default = false;  // may be omitted
  Value default_value;       // its value then; none (std::monostate) for "not given"
  std::string unset_doc;     // help text for an omitted argument without a value ("step")
};

// What a run has written: endframe's summary lists a frame's files, and writecache's
// `append` adds grids to a .vdb file this run wrote (so a frame's grids share a file).
struct RunLog {
  using Clock = std::chrono::steady_clock;
  Clock::time_point start = Clock::now(), frame_start = Clock::now();
  int frames_done = 0;
  std::vector<std::string> frame_files;  // written since the last endframe
  // The grids of the .vdb files written lately (this frame's; at most kRecentVdbFiles,
  // the most recent last, so a script without endframe does not hold every frame).
  static constexpr size_t kRecentVdbFiles = 8;
  std::vector<std::pair<std::string, std::vector<std::pair<std::string, GridRef>>>> vdb_files;
};

// A value with its static type: what a host program (the Python module) hands scripts
// and builtins, and gets back from them.
struct TypedValue {
  Value value;
  Type type;
};

// Command-line overrides of render settings (felt run --width --height --step -o).
struct RenderOverrides {
  int width = 0, height = 0;
  float step = 0;
  std::string output;
  int frame = -1;      // fills %04d in output names when set
  std::string suffix;  // inserted before the extension of every file written (wedges)
  // felt run --strip K/N: render() makes strip K of N of its image (RenderSettings::strip),
  // written as an EXR strip named NAME.stripKofN.exr (felt assemble joins them).
  int strip = 0, strips = 0;
  // What the strips of one render share (Image::render_id): a hash of the script's text,
  // its params and these overrides but the strip, set by the driver.
  uint64_t job = 0;
  // The images a run wrote under -o, so a second render() onto the same file is an error.
  std::shared_ptr<std::set<std::string>> written = std::make_shared<std::set<std::string>>();
  std::shared_ptr<RunLog> log = std::make_shared<RunLog>();
  // Where set, render() also appends each image it makes here (Python's felt.render
  // returns them), and an empty path then writes no file.
  std::shared_ptr<std::vector<Image>> images;
};

// What an implementation receives: arguments already converted to the parameter types,
// read by name (pbrt's ParameterDictionary): `a.number("step")` is the script's value or
// the registered default. An optional parameter registered without a value is absent
// unless the script passes it: test `a.given("shadowstep")` rather than a sentinel.
struct CallArgs {
  const std::vector<Param>* params = nullptr;
  std::vector<Value> values;    // in parameter order; std::monostate where not given
  std::ostream* out = nullptr;  // print's destination
  std::ostream* err = nullptr;  // the driver's error stream: statistics, warnings
  const RenderOverrides* render = nullptr;

  bool given(std::string_view name) const;
  const Value& get(std::string_view name) const;  // the value, given or default
  float number(std::string_view name) const { return get(name).as_float(); }
  int64_t integer(std::string_view name) const { return get(name).as_int(); }
  const Field& field(std::string_view name) const { return get(name).as_field(); }
  const Vec3& vector(std::string_view name) const { return get(name).as_vector(); }
  const std::string& string(std::string_view name) const { return get(name).as_string(); }
  const Domain& domain(std::string_view name) const { return get(name).as_domain(); }
  const std::shared_ptr<Cache>& cache(std::string_view name) const { return get(name).as_cache(); }
  const Mesh& shape(std::string_view name) const { return get(name).as_shape(); }
  const ParticleSet& particles(std::string_view name) const { return get(name).as_particles(); }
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
// An optional parameter with no value of its own: absent (CallArgs::given is false) unless
// passed; `doc` says what omitting it means, for `felt help` ("step", "bounds", "none").
Param unset_param(const std::string& name, Type t, std::string doc);
void add_overload(Builtin& b, std::vector<Param> params, Type result, std::function<Value(const CallArgs&)> impl);
void register_render_builtins(Registry& r);    // builtins_render.cpp
void register_shape_builtins(Registry& r);     // builtins_shape.cpp
void register_fluid_builtins(Registry& r);     // builtins_fluid.cpp
void register_particle_builtins(Registry& r);  // builtins_particles.cpp

// Overload resolution, one rule for the checker and the Python module: the cheapest
// viable overload by promotions, named arguments mapped by name. On success order[i] is
// the argument (positional first, then named) that fills parameter i, or -1 for its
// default (empty for a variadic overload). Otherwise nullptr, and `why` says so ("no
// overload of 'grad' takes (shape); candidates are: ..." or ambiguous), `what` naming
// what was called.
const Overload* resolve_overload(const Builtin& b, const std::vector<Type>& positional,
                                 const std::vector<std::pair<std::string, Type>>& named, std::vector<int>& order,
                                 std::string& why, const std::string& what);
// One overload's cost for these argument types by that rule (the sum of the promotions),
// with `order` as above; -1 when it does not take them.
int overload_cost(const Overload& o, const std::vector<Type>& positional,
                  const std::vector<std::pair<std::string, Type>>& named, std::vector<int>& order);

// What an overload's implementation receives (CallArgs::values): for each parameter the
// argument `order` names (resolve_overload's), converted to the parameter's type, or its
// default. Shared by the interpreter and the Python module.
std::vector<Value> bind_arguments(const Overload& o, const std::vector<int>& order, const std::vector<Value>& values,
                                  const std::vector<Type>& types);
// print's line: the values formatted (format_value), separated by spaces.
std::string print_line(const std::vector<Value>& values, const std::vector<Type>& types);

// The names scripts give interpolations ("linear", "cubic") and outsides ("background",
// "extrapolate", "periodic"); felt::Error for any other.
Interpolation interpolation_named(const std::string& s);
Outside outside_named(const std::string& s);
Storage storage_named(const std::string& s);  // "auto", "dense", "sparse"

// Converts a value of type `from` to `to` along the promotion ladder (int -> float ->
// scalarfield, vector -> vectorfield, matrix -> matrixfield).
Value convert(const Value& v, const Type& from, const Type& to);

// A host's value (a Python list) as a parameter of type `to`: as convert, and an array
// also element by element up its ladder (a list of floats is a scalarfield[] where one is
// wanted; a script's float[] variable is not: scripts have no such conversion). -1 when
// it does not convert.
int host_conversion_cost(const Type& from, const Type& to);
Value convert_host(const Value& v, const Type& from, const Type& to);

// print's formatting: floats as the shortest decimal that reads back as the same
// float32, vectors as (x, y, z), matrices as
// ((a, b, c), (d, e, f), (g, h, i)), arrays as [a, b].
std::string format_value(const Value& v, const Type& t);

}  // namespace felt::lang
