// The checker: static types, name resolution and overload resolution over the whole
// program before anything runs. Annotates the AST for the interpreter.
#pragma once

#include <map>
#include <string>

#include "lang/ast.h"

namespace felt::lang {

// Checks `prog`; every error and warning goes to `diags` (all of them, not just the
// first). `overrides` are the --set name=value pairs, validated against the program's
// `param` declarations.
// `overrides` are --set's strings, `param_types` the types of params given as values
// (RunOptions::param_values): each must name a param and convert to its type. A host
// that reads the script's top-level variables and last result (Python) sets
// `host_reads_results`: they are then not "unused".
void check_script(Script& prog, Diagnostics& diags, const std::map<std::string, std::string>& overrides = {},
                  const std::map<std::string, Type>& param_types = {}, bool host_reads_results = false);

// Binary operator typing shared with the interpreter; Kind::Error if not allowed.
Type binary_result(Tok op, const Type& a, const Type& b);

}  // namespace felt::lang
