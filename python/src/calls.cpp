// The builtin registry and the standard library, callable from Python: felt.grad(f),
// felt.render(...), felt.nacelle(...). One path for every builtin: the arguments convert
// to typed values, the registry's overload resolution picks the overload (as in
// scripts), its implementation runs without the GIL.
#include <pybind11/stl.h>

#include <sstream>

#include "lang/driver.h"
#include "unlocked.h"
#include "util/error.h"
#include "values.h"

namespace felt::python {

namespace {

using lang::Kind;
using lang::Type;
using lang::TypedValue;

void write_to(const char* stream, const std::string& text) {
  if (!text.empty()) py::module_::import("sys").attr(stream).attr("write")(text);
}

// Pixels as an (H, W, C) float32 array, without a copy.
py::array pixel_array(std::vector<float> values, int width, int height, size_t channels) {
  auto* pixels = new std::vector<float>(std::move(values));
  py::capsule owner(pixels, [](void* p) { delete static_cast<std::vector<float>*>(p); });
  return py::array_t<float>({py::ssize_t(height), py::ssize_t(width), py::ssize_t(channels)}, pixels->data(), owner);
}

// An image as an (H, W, 4) array of premultiplied linear RGBA; one with layers (volpath's
// AOVs) as (image, {name: (H, W, C) array}).
py::object image_result(Image image) {
  py::array rgba = pixel_array(std::move(image.rgba), image.width, image.height, 4);
  if (image.layers.empty()) return rgba;
  py::dict aovs;
  for (ImageLayer& l : image.layers)
    aovs[py::str(l.name)] = pixel_array(std::move(l.values), image.width, image.height, l.channels.size());
  return py::make_tuple(rgba, aovs);
}

py::object call_builtin(const std::string& name, py::args args, py::kwargs kwargs) {
  const lang::Builtin* b = lang::builtins().find(name);
  if (!b) throw py::attribute_error("felt has no builtin named '" + name + "'");
  std::vector<Converted> given;
  std::vector<std::string> names;
  for (py::handle a : args) given.push_back(to_value(a));
  for (const auto& [k, v] : kwargs) {
    given.push_back(to_value(v));
    names.push_back(k.cast<std::string>());
  }
  std::vector<TypedValue> chosen;
  if (auto fit = choose_readings(*b, given, names)) chosen = std::move(*fit);
  else
    for (const Converted& c : given) chosen.push_back(c.natural());  // for the message
  std::vector<Type> positional;
  std::vector<std::pair<std::string, Type>> named;
  for (size_t i = 0; i < chosen.size(); ++i)
    if (i < args.size()) positional.push_back(chosen[i].type);
    else named.emplace_back(names[i - args.size()], chosen[i].type);
  std::vector<int> order;
  std::string why;
  const lang::Overload* o = lang::resolve_overload(*b, positional, named, order, why, "overload of felt." + name);
  if (!o) throw py::type_error(why);
  std::vector<lang::Value> values;
  std::vector<Type> types;
  for (const TypedValue& c : chosen) {
    values.push_back(c.value);
    types.push_back(c.type);
  }
  std::ostringstream out, err;
  if (o->variadic) {  // print
    write_to("stdout", lang::print_line(values, types) + "\n");
    return py::none();
  }
  lang::RenderOverrides render;
  render.images = std::make_shared<std::vector<Image>>();
  lang::CallArgs ca;
  ca.params = &o->params;
  ca.out = &out;
  ca.err = &err;
  ca.render = &render;
  ca.values = lang::bind_arguments(*o, order, values, types);
  lang::Value result;
  {
    const Unlocked unlocked;
    try {
      result = o->impl(ca);
    } catch (const Error&) { throw; } catch (const std::bad_alloc&) {
      throw;
    } catch (const std::exception& e) {  // a dependency's exception, named by the builtin
      throw Error(name + ": " + e.what());
    }
  }
  write_to("stdout", out.str());
  write_to("stderr", err.str());
  if (!render.images->empty()) return image_result(std::move(render.images->back()));
  return from_value({std::move(result), o->result});
}

// A function of the standard library, called through a one-line script whose
// arguments are host values: the checker resolves the overload as for any script.
py::object call_library(const std::string& name, py::args args) {
  lang::ScriptOptions options;
  std::string call = name + "(";
  // The library's overloads choose how each argument reads (a list of three fields is a
  // scalarfield[], not a vector); the script's checker then resolves the call.
  std::vector<TypedValue> chosen;
  std::vector<Converted> given;
  for (py::handle a : args) given.push_back(to_value(a));
  const lang::Builtin* overloads = lang::library_overloads(name);
  if (auto fit = overloads ? choose_readings(*overloads, given, {}) : std::nullopt) chosen = std::move(*fit);
  else
    for (const Converted& c : given) chosen.push_back(c.natural());  // the checker says why
  for (size_t k = 0; k < chosen.size(); ++k)
    if (chosen[k].type.is_error()) chosen[k] = to_script_value(args[k]);  // an empty list: refused
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string arg = "felt_python_arg" + std::to_string(k);
    options.host_values[arg] = chosen[k];
    call += (k ? ", " : "") + arg;
  }
  call += ");\n";
  TypedValue result;
  lang::ScriptOptions::Failure failure;
  options.last_value = &result;
  options.failure = &failure;
  std::ostringstream out, err;
  int rc;
  {
    const Unlocked unlocked;
    rc = lang::run_script_text("<felt." + name + ">", call, options, out, err);
  }
  write_to("stdout", out.str());
  write_to("stderr", err.str());
  if (rc != 0) {
    // The message without the one-line script's position and source line.
    if (failure.message.find("no overload") != std::string::npos ||
        failure.message.find("no function") != std::string::npos ||
        failure.message.find("unknown function") != std::string::npos)
      throw py::type_error("felt." + name + ": " + failure.message);
    // An error inside the library names its line there (lib/felt/*.felt), source shown.
    const bool inside = failure.file != "<felt." + name + ">" && !failure.file.empty();
    PyErr_SetString(error_type().ptr(), ("felt." + name + ": " + (inside ? failure.text : failure.message)).c_str());
    throw py::error_already_set();
  }
  return from_value(result);
}

std::string help_text(const std::string& name) {
  std::ostringstream s;
  if (!lang::print_help(name, s)) throw py::attribute_error("felt has no builtin named '" + name + "'");
  return s.str();
}

// Every builtin's overloads, for the stub generator: (name, doc, [(result, [(param,
// type, default or None)])]).
py::list registry() {
  py::list all;
  for (const auto& [name, b] : lang::builtins().all()) {
    py::list overloads;
    for (const lang::Overload& o : b.overloads) {
      py::list params;
      for (const lang::Param& p : o.params)
        params.append(
            py::make_tuple(p.name, p.type.kind == Kind::Error ? std::string("T[]") : type_name(p.type), p.has_default));
      overloads.append(py::make_tuple(type_name(o.result), params, o.variadic));
    }
    all.append(py::make_tuple(name, b.doc, overloads));
  }
  return all;
}

py::list library() {
  py::list all;
  for (const lang::LibraryFunction& f : lang::library_functions())
    all.append(py::make_tuple(f.name, f.signature, f.comment));
  return all;
}

}  // namespace

void bind_calls(py::module_& m) {
  m.def("call", &call_builtin, py::arg("name"),
        "call the builtin `name` with FELT's overload resolution (felt.<name>(...) does this)");
  m.def("call_library", &call_library, py::arg("name"), "call a function of the FELT standard library (lib/felt)");
  m.def("help", &help_text, py::arg("name"), "the text of `felt help NAME`");
  m.def("registry", &registry, "every builtin with its overloads (for the stubs)");
  m.def("library", &library, "every standard-library function: (name, signature, comment)");
}

}  // namespace felt::python
