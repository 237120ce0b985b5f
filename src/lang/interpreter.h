// The interpreter: runs a checked program. Field values are engine graphs, so building
// `sf1 + sf2` costs O(1) whatever the fields are.
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <string>

#include "lang/ast.h"
#include "lang/builtins.h"

namespace felt::lang {

struct RunOptions {
  std::ostream* out = nullptr;                   // print's destination
  std::ostream* err = nullptr;                   // statistics and warnings of builtins
  std::map<std::string, std::string> overrides;  // --set name=value
  int max_call_depth = 2000;
  // Statements a run may execute before it is stopped (0: no limit). For fuzzing and
  // sandboxed runs; an ordinary `felt run` has no limit.
  uint64_t max_steps = 0;
  RenderOverrides render;
  // From a host program (the Python module): params given as values, converted to the
  // params' types (the checker has checked that they convert); the values of
  // Script::host_globals; and, after a run, the script's top-level variables and the
  // value of the last expression statement it ran at the top level.
  std::map<std::string, TypedValue> param_values;
  std::map<std::string, TypedValue> host_values;
  std::map<std::string, TypedValue>* variables = nullptr;
  TypedValue* last_value = nullptr;
};

// Throws ScriptError (with the failing construct's position) on a runtime error.
void interpret(const Script& prog, const RunOptions& options);

}  // namespace felt::lang
