// The `_felt` extension module under the `felt` package (python/felt/__init__.py).
#include "felt/version.h"
#include "lang/source.h"
#include "util/cancel.h"
#include "util/error.h"
#include "values.h"

namespace felt::python {

namespace {
// Owned for the life of the process (never released: the interpreter may be gone when
// static destructors run).
py::handle g_error, g_script_error;
}  // namespace

py::object error_type() { return py::reinterpret_borrow<py::object>(g_error); }
py::object script_error_type() { return py::reinterpret_borrow<py::object>(g_script_error); }

}  // namespace felt::python

PYBIND11_MODULE(_felt, m) {
  namespace py = pybind11;
  using namespace felt::python;
  m.doc() = "FELT's engine: fields, caches, shapes, scripts and renders (the felt package wraps it)";
  m.attr("__version__") = FELT_VERSION;
  // felt.Error: anything the user can fix (a missing file, an absurd parameter, a domain
  // too large for memory), with FELT's message. felt.ScriptError: a script's error,
  // with its position.
  py::exception<felt::Error> error(m, "Error", PyExc_RuntimeError);
  g_error = error.inc_ref();
  g_script_error = py::exception<felt::lang::ScriptError>(m, "ScriptError", error.ptr()).inc_ref();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const felt::Cancelled& e) {
      // Ctrl-C during long work (python/src/unlocked.h); a spent time limit is an error.
      if (e.interrupted()) PyErr_SetNone(PyExc_KeyboardInterrupt);
      else PyErr_SetString(g_error.ptr(), e.what());
    } catch (const felt::Error& e) { PyErr_SetString(g_error.ptr(), e.what()); } catch (const py::cast_error& e) {
      // The last resort for a conversion no argument check caught: a TypeError, not
      // pybind11's "Unable to cast Python instance..." as a RuntimeError.
      PyErr_SetString(PyExc_TypeError,
                      (std::string("an argument of a type FELT cannot take here (") + e.what() + ")").c_str());
    }
  });
  bind_fields(m);
  bind_grids(m);
  bind_scene(m);
  bind_calls(m);
  bind_scripts(m);
  // The classes and exceptions present themselves as the package's (felt.Field).
  for (const char* name : {"Error", "ScriptError", "Field", "Domain", "Cache", "Shape", "Particles", "Camera", "Light"})
    m.attr(name).attr("__module__") = "felt";
}
