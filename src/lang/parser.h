// The parser: tokens to AST, resolving includes; syntax errors go to diagnostics.
#pragma once

#include <functional>
#include <optional>
#include <string>

#include "lang/ast.h"

namespace felt::lang {

// Reads an included file: returns its text, or nullopt if it cannot be read.
using FileReader = std::function<std::optional<std::string>(const std::string& path)>;

// Parses the standard library prelude first (so a script may replace one of its
// functions), then `path` (its text given) and everything it includes (paths relative
// to the including file). Errors are collected; the returned script is complete where
// parsing succeeded.
Script parse_script(const std::string& path, const std::string& text, Diagnostics& diags, const FileReader& reader,
                    bool with_prelude = true);

}  // namespace felt::lang
