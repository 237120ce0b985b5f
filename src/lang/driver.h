// Running and checking script files: what `felt run` and `felt check` do.
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "lang/builtins.h"

namespace felt::lang {

struct ScriptOptions {
  std::map<std::string, std::string> overrides;  // --set name=value
  bool check_only = false;                       // parse and check, run nothing
  uint64_t max_steps = 0;                        // see RunOptions::max_steps
  RenderOverrides render;                        // felt run --width --height --step -o
  // felt run --sandbox DIR: writes outside DIR and reads outside it and `readable` are
  // refused (util/sandbox.h), and unless set otherwise the run stops after kSandboxSteps
  // statements or kSandboxSeconds and within a 1 GiB memory limit (FELT_MEMORY_LIMIT
  // still applies). For untrusted scripts and the fuzzers. Empty: no sandbox.
  std::string sandbox;
  std::vector<std::string> readable;  // felt run --allow-read DIR
  double time_limit = 0;              // seconds; 0: none (kSandboxSeconds in a sandbox)
  // From a host program (the Python module; lang/interpreter.h RunOptions says more):
  // params given as values, variables the host defines (`host_values`, visible to the
  // script as globals), and where the run's top-level variables, its last top-level
  // expression's value and its first error go.
  std::map<std::string, TypedValue> param_values;
  // Other readings of a param value, in order (a Python [1, 2, 3] is a vector or an
  // int[]): the param takes the first of its value and these that converts to its
  // declared type (host_conversion_cost).
  std::map<std::string, std::vector<TypedValue>> param_alternatives;
  std::map<std::string, TypedValue> host_values;
  std::map<std::string, TypedValue>* variables = nullptr;
  TypedValue* last_value = nullptr;
  struct Failure {
    std::string file;  // empty for an error of no script position (a bad --set)
    int line = 0, column = 0;
    std::string message;  // without the position
    std::string text;     // every error, formatted as `felt run` prints them
  };
  // Where set, a failed run's errors go here instead of to the error stream.
  Failure* failure = nullptr;
};
constexpr uint64_t kSandboxSteps = 10000000;
constexpr uint64_t kSandboxMemory = uint64_t(1) << 30;
constexpr double kSandboxSeconds = 600;

// Exit status: 0 success, 1 a script error (syntax, type or runtime; reported as
// file:line:col: error: ... with the source line), 2 a usage error (a bad --set, a
// missing script). `out` receives print output; `err` diagnostics.
int run_script(const std::string& path, const ScriptOptions& options, std::ostream& out, std::ostream& err);

// The same for script text held in memory (tests, fuzzing); `path` names it in messages.
int run_script_text(const std::string& path, const std::string& text, const ScriptOptions& options, std::ostream& out,
                    std::ostream& err);

// The functions of the standard library (lib/felt/*.felt), each overload once, in file
// order, with the comment above it.
struct LibraryFunction {
  std::string name;
  std::string signature;  // "vectorfield nacelle(scalarfield Lo, scalarfield Lr, int iterations)"
  std::string comment;
  std::string file;  // "nacelle.felt"
};
const std::vector<LibraryFunction>& library_functions();
// The library's overloads of `name` as a builtin's (parameter types, no implementation),
// for a host's overload resolution (resolve_overload, overload_cost); nullptr if the
// library has no function of that name.
const Builtin* library_overloads(const std::string& name);

// `felt help` (all builtins, one line each) and `felt help NAME` (a builtin or a
// library function); false if unknown.
bool print_help(const std::string& name, std::ostream& out);

}  // namespace felt::lang
