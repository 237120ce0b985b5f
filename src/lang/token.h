// Tokens of the FELT language.
#pragma once

#include <string>

#include "lang/source.h"

namespace felt::lang {

enum class Tok {
  End,
  Ident,
  Int,
  Float,
  String,
  // keywords
  KwFunc,
  KwReturn,
  KwIf,
  KwElse,
  KwFor,
  KwWhile,
  KwBreak,
  KwContinue,
  KwTrue,
  KwFalse,
  KwInclude,
  KwParam,
  // punctuation and operators
  LParen,
  RParen,
  LBrace,
  RBrace,
  LBracket,
  RBracket,
  Comma,
  Semi,
  Plus,
  Minus,
  Star,
  Slash,
  Percent,
  Caret,
  Bang,
  Assign,
  PlusAssign,
  MinusAssign,
  StarAssign,
  SlashAssign,
  PlusPlus,
  MinusMinus,
  Eq,
  Ne,
  Lt,
  Le,
  Gt,
  Ge,
  AndAnd,
  OrOr,
};

const char* tok_name(Tok t);

struct Token {
  Tok kind = Tok::End;
  std::string text;  // identifier name, literal spelling, string contents
  Loc loc;
};

}  // namespace felt::lang
