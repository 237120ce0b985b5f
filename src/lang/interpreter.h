// The interpreter: runs a checked program. Field values are engine graphs, so building
// `sf1 + sf2` costs O(1) whatever the fields are.
#pragma once

#include <map>
#include <ostream>
#include <string>

#include "lang/ast.h"

namespace felt::lang {

struct RunOptions {
  std::ostream* out = nullptr;                  // print's destination
  std::map<std::string, std::string> overrides;  // --set name=value
  int max_call_depth = 2000;
};

// Throws ScriptError (with the failing construct's position) on a runtime error.
void run_program(const Program& prog, const RunOptions& options);

}  // namespace felt::lang
