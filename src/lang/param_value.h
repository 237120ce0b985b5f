// Parsing of --set values for script params.
#pragma once

#include <string>

#include "lang/types.h"
#include "lang/value.h"

namespace felt::lang {

// Parses `text` as a value of `type` (int, float, bool, string, vector "x,y,z").
// On failure returns false and says why in `why`.
bool parse_param_value(const Type& type, const std::string& text, Value& out, std::string& why);

}  // namespace felt::lang
