// The lexer: source text to tokens, with positions; lexical errors go to diagnostics.
#pragma once

#include <vector>

#include "lang/token.h"

namespace felt::lang {

// Always ends with an End token. Comments are // to end of line and /* ... */.
std::vector<Token> lex(const SourceFile& file, Diagnostics& diags);

}  // namespace felt::lang
