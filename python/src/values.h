// What the Python module shares between its files: the Python face of FELT's values
// and the one conversion between Python objects and the language's typed values.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>

#include "field/tape.h"
#include "lang/builtins.h"

namespace felt::python {

namespace py = pybind11;

// A field as Python holds it: the graph, and its program compiled on first evaluation
// (under the GIL) so that evaluating the same field again compiles nothing.
struct PyField {
  Field field;
  mutable std::shared_ptr<const Tape> tape;
  const Tape& program() const;
};

// A Python argument as the language sees it: the types it can read as, most natural
// first. Three numbers are a vector, or an array of numbers; three triples a matrix, or a
// vector[]; a list's elements may also promote up their ladder (a list of floats is a
// scalarfield[] where one is wanted). The callee's parameter types choose
// (choose_readings), as overload resolution chooses between promotions in scripts.
struct Converted {
  struct Reading {
    lang::TypedValue value;
    lang::Type as;  // value.type, or an array type its elements convert to
  };
  std::vector<Reading> readings;
  lang::TypedValue natural() const { return readings.front().value; }
};

// Python -> FELT: bool, int, float (and NumPy scalars), str, the module's classes,
// 3-sequences (vector), 3x3 (matrix), NumPy arrays and lists (arrays). Throws
// py::type_error naming the object's type, py::value_error for an array of a shape no
// FELT type has.
Converted to_value(py::handle obj);
// The readings of a call's arguments (positional, then named) that `callee` takes most
// cheaply by resolve_overload's rule, ties going to the more natural readings, converted
// to the chosen types; nullopt when no combination fits any overload.
std::optional<std::vector<lang::TypedValue>> choose_readings(const lang::Builtin& callee,
                                                             const std::vector<Converted>& args,
                                                             const std::vector<std::string>& names);
// FELT -> Python: numbers, str, tuples for vectors and matrices, the module's classes,
// NumPy arrays for float[], int[] and vector[], lists for other arrays, None for void.
py::object from_value(const lang::TypedValue& v);

// A value for a name a script sees (a global of felt.run_source, an argument of a
// library function): an empty list has no element type there, so it is a TypeError.
lang::TypedValue to_script_value(py::handle obj);

// The operand of a field operator: a field, a number, a vector or a matrix; nullopt for
// anything else (the operator then returns NotImplemented).
std::optional<Field> field_operand(py::handle obj);

// Points for evaluation: any array-like of shape (..., 3) as contiguous float32 (copied
// only when it is not one already); py::value_error names the shape otherwise.
py::array_t<float, py::array::c_style | py::array::forcecast> points_array(py::handle obj, const char* what);

// A NumPy array whose memory is a grid's values, indexed [i, j, k] (and [c] for vector
// grids), read-only, keeping the grid alive: no copy.
py::array grid_array(const GridRef& grid);

// Keeps a Python object alive from C++ (a NumPy array under a grid). The last release
// may happen on a thread without the GIL: it takes the GIL to drop the reference.
std::shared_ptr<const void> keep_alive(py::object obj);

// Raised for felt::Error: felt.Error (a RuntimeError), and felt.ScriptError under it.
py::object error_type();
py::object script_error_type();

void bind_fields(py::module_& m);
void bind_grids(py::module_& m);
void bind_scene(py::module_& m);  // shapes, particles, cameras, lights
void bind_calls(py::module_& m);  // the builtin registry and the standard library
void bind_scripts(py::module_& m);

}  // namespace felt::python
