// Scripts from Python: felt.run(path), felt.run_source(text), with params given as
// Python values and the script's variables returned; felt.cli (python3 -m felt).
#include <pybind11/stl.h>

#include <sstream>
#include <streambuf>

#include "cli.h"
#include "lang/driver.h"
#include "unlocked.h"
#include "util/parallel.h"
#include "util/progress.h"
#include "values.h"

namespace felt::python {

namespace {

// A stream that hands what a script writes to a Python file (sys.stdout, sys.stderr)
// whenever it is flushed, taking the GIL to do so: print output and statistics appear
// as the script runs, not at its end.
class PythonStreamBuf : public std::stringbuf {
 public:
  explicit PythonStreamBuf(const char* name) : name_(name) {}
  ~PythonStreamBuf() override { forward(); }
  int sync() override {
    forward();
    return 0;
  }
  void forward() {
    const std::string text = str();
    if (text.empty()) return;
    str(std::string());
    py::gil_scoped_acquire gil;
    py::module_::import("sys").attr(name_).attr("write")(text);
  }

 private:
  const char* name_;
};

// What felt.run and felt.run_source take beside the script: the CLI's limits.
struct Limits {
  uint64_t max_steps = 0;
  double time_limit = 0;
  std::string sandbox;
  std::vector<std::string> allow_read;
};

py::dict run_with(const std::string& name, const std::optional<std::string>& text, py::object params,
                  py::object globals, const Limits& limits) {
  lang::ScriptOptions options;
  options.max_steps = limits.max_steps;
  if (!(limits.time_limit >= 0)) throw py::value_error("time_limit must be a number of seconds >= 0");
  options.time_limit = limits.time_limit;
  options.sandbox = limits.sandbox;
  options.readable = limits.allow_read;
  if (!params.is_none())
    for (const auto& [k, v] : params.cast<py::dict>()) {
      const std::string param = k.cast<std::string>();
      const Converted c = to_value(v);
      options.param_values[param] = c.natural();
      for (size_t i = 1; i < c.readings.size(); ++i) {
        const Converted::Reading& r = c.readings[i];
        if (r.as == r.value.type) options.param_alternatives[param].push_back(r.value);
      }
    }
  if (!globals.is_none())
    for (const auto& [k, v] : globals.cast<py::dict>()) options.host_values[k.cast<std::string>()] = to_script_value(v);
  std::map<std::string, lang::TypedValue> variables;
  lang::ScriptOptions::Failure failure;
  options.variables = &variables;
  options.failure = &failure;
  int rc;
  bool interrupted = false;
  {
    PythonStreamBuf out_buf("stdout"), err_buf("stderr");
    std::ostream out(&out_buf), err(&err_buf);
    const Unlocked unlocked;
    rc = text ? lang::run_script_text(name, *text, options, out, err) : lang::run_script(name, options, out, err);
    interrupted = unlocked.interrupted();
    out.flush();
    err.flush();
  }
  if (rc != 0 && interrupted) raise_keyboard_interrupt();
  if (rc != 0) {
    py::object e = script_error_type()(failure.text.empty() ? failure.message : failure.text);
    e.attr("file") = failure.file.empty() ? py::object(py::none()) : py::object(py::str(failure.file));
    e.attr("line") = failure.line;
    e.attr("column") = failure.column;
    e.attr("message") = failure.message;
    PyErr_SetObject(script_error_type().ptr(), e.ptr());
    throw py::error_already_set();
  }
  py::dict result;
  for (const auto& [k, v] : variables) result[py::str(k)] = from_value(v);
  return result;
}

}  // namespace

void bind_scripts(py::module_& m) {
  m.def(
      "run",
      [](const std::string& path, py::object params, uint64_t max_steps, double time_limit, const std::string& sandbox,
         const std::vector<std::string>& allow_read) {
        return run_with(path, std::nullopt, params, py::none(), {max_steps, time_limit, sandbox, allow_read});
      },
      py::arg("path"), py::arg("params") = py::none(), py::kw_only(), py::arg("max_steps") = 0,
      py::arg("time_limit") = 0.0, py::arg("sandbox") = "", py::arg("allow_read") = std::vector<std::string>(),
      R"doc(Run a .felt script; returns its top-level variables as a dict.

params={name: value} sets the script's `param` declarations from Python values of any
type (fields, domains, caches, shapes included), as --set does from the command line.
max_steps, time_limit (seconds), sandbox (a folder) and allow_read (folders) are felt
run's --max-steps, --time-limit, --sandbox and --allow-read. Ctrl-C stops the run with
KeyboardInterrupt. A failed run raises felt.ScriptError with .file, .line, .column and
.message.)doc");
  m.def(
      "run_source",
      [](const std::string& text, py::object params, py::object globals, const std::string& name, uint64_t max_steps,
         double time_limit, const std::string& sandbox, const std::vector<std::string>& allow_read) {
        return run_with(name, text, params, globals, {max_steps, time_limit, sandbox, allow_read});
      },
      py::arg("text"), py::arg("params") = py::none(), py::arg("globals") = py::none(), py::arg("name") = "<python>",
      py::kw_only(), py::arg("max_steps") = 0, py::arg("time_limit") = 0.0, py::arg("sandbox") = "",
      py::arg("allow_read") = std::vector<std::string>(),
      R"doc(Run FELT source text; returns its top-level variables as a dict.

params as for felt.run; globals={name: value} defines variables the script uses without
declaring them. `name` names the text in error messages. The limits as for felt.run;
the text, like a script file, is at most 64 MiB.)doc");
  m.def(
      "cli",
      [](std::vector<std::string> argv) {
        std::vector<char*> args;
        for (std::string& a : argv) args.push_back(a.data());
        args.push_back(nullptr);
        py::module_::import("sys").attr("stdout").attr("flush")();
        const Unlocked unlocked;
        return cli_main(int(args.size()) - 1, args.data());
      },
      py::arg("argv"), "run the felt command line with argv (argv[0] the program name); returns the exit status");
  m.def(
      "set_threads",
      [](int threads) {
        if (threads < 0)
          throw py::value_error("set_threads: threads must be 0 (all cores) or more, got " + std::to_string(threads));
        set_thread_count(threads);
      },
      py::arg("threads"),
      "worker threads for evaluation, caching and rendering (0: all cores); results never depend on it");
  m.def("threads", &thread_count, "the number of worker threads in use");
  m.def("set_progress", &set_progress_enabled, py::arg("enabled"),
        "progress bars on stderr for long work (caching, rendering, frame loops), when stderr is a terminal");
}

}  // namespace felt::python
