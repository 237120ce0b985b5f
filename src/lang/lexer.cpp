// Hand-written lexer.
#include "lang/lexer.h"

#include <cctype>
#include <unordered_map>

namespace felt::lang {

const char* tok_name(Tok t) {
  switch (t) {
    case Tok::End: return "end of file";
    case Tok::Ident: return "identifier";
    case Tok::Int: return "integer";
    case Tok::Float: return "number";
    case Tok::String: return "string";
    case Tok::KwFunc: return "'func'";
    case Tok::KwReturn: return "'return'";
    case Tok::KwIf: return "'if'";
    case Tok::KwElse: return "'else'";
    case Tok::KwFor: return "'for'";
    case Tok::KwWhile: return "'while'";
    case Tok::KwBreak: return "'break'";
    case Tok::KwContinue: return "'continue'";
    case Tok::KwTrue: return "'true'";
    case Tok::KwFalse: return "'false'";
    case Tok::KwInclude: return "'include'";
    case Tok::KwParam: return "'param'";
    case Tok::LParen: return "'('";
    case Tok::RParen: return "')'";
    case Tok::LBrace: return "'{'";
    case Tok::RBrace: return "'}'";
    case Tok::LBracket: return "'['";
    case Tok::RBracket: return "']'";
    case Tok::Comma: return "','";
    case Tok::Semi: return "';'";
    case Tok::Plus: return "'+'";
    case Tok::Minus: return "'-'";
    case Tok::Star: return "'*'";
    case Tok::Slash: return "'/'";
    case Tok::Percent: return "'%'";
    case Tok::Caret: return "'^'";
    case Tok::Bang: return "'!'";
    case Tok::Assign: return "'='";
    case Tok::PlusAssign: return "'+='";
    case Tok::MinusAssign: return "'-='";
    case Tok::StarAssign: return "'*='";
    case Tok::SlashAssign: return "'/='";
    case Tok::PlusPlus: return "'++'";
    case Tok::MinusMinus: return "'--'";
    case Tok::Eq: return "'=='";
    case Tok::Ne: return "'!='";
    case Tok::Lt: return "'<'";
    case Tok::Le: return "'<='";
    case Tok::Gt: return "'>'";
    case Tok::Ge: return "'>='";
    case Tok::AndAnd: return "'&&'";
    case Tok::OrOr: return "'||'";
  }
  return "?";
}

std::vector<Token> lex(const SourceFile& file, Diagnostics& diags) {
  static const std::unordered_map<std::string, Tok> keywords = {
      {"func", Tok::KwFunc}, {"return", Tok::KwReturn}, {"if", Tok::KwIf},           {"else", Tok::KwElse},
      {"for", Tok::KwFor},   {"while", Tok::KwWhile},   {"break", Tok::KwBreak},     {"continue", Tok::KwContinue},
      {"true", Tok::KwTrue}, {"false", Tok::KwFalse},   {"include", Tok::KwInclude}, {"param", Tok::KwParam}};
  const std::string& s = file.text;
  std::vector<Token> out;
  // A UTF-8 byte-order mark (editors on Windows write one) is not part of the script;
  // columns count from after it.
  const bool bom = s.compare(0, 3, "\xEF\xBB\xBF") == 0;
  size_t i = bom ? 3 : 0;
  int line = 1;
  size_t line_start = i;
  auto loc_at = [&](size_t pos) { return Loc{&file, line, int(pos - line_start) + 1}; };
  auto newline = [&](size_t pos) {
    ++line;
    line_start = pos + 1;
  };
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      newline(i);
      ++i;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') ++i;
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      const Loc start = loc_at(i);
      i += 2;
      bool closed = false;
      while (i < s.size()) {
        if (s[i] == '*' && i + 1 < s.size() && s[i + 1] == '/') {
          i += 2;
          closed = true;
          break;
        }
        if (s[i] == '\n') newline(i);
        ++i;
      }
      if (!closed) diags.error(start, "unterminated comment");
      continue;
    }
    Token t;
    t.loc = loc_at(i);
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      size_t j = i;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
      t.text = s.substr(i, j - i);
      auto kw = keywords.find(t.text);
      t.kind = kw == keywords.end() ? Tok::Ident : kw->second;
      i = j;
      out.push_back(std::move(t));
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) ||
        (c == '.' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])))) {
      size_t j = i;
      bool is_float = false;
      while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
      if (j < s.size() && s[j] == '.') {
        is_float = true;
        ++j;
        while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
      }
      if (j < s.size() && (s[j] == 'e' || s[j] == 'E')) {
        size_t k = j + 1;
        if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
        if (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]))) {
          is_float = true;
          j = k;
          while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
        }
      }
      if (j < s.size() && (s[j] == 'f' || s[j] == 'F')) {  // C-style 1.0f
        is_float = true;
        t.text = s.substr(i, j - i);
        ++j;
      } else {
        t.text = s.substr(i, j - i);
      }
      t.kind = is_float ? Tok::Float : Tok::Int;
      if (j < s.size() && (std::isalpha(static_cast<unsigned char>(s[j])) || s[j] == '_')) {
        diags.error(loc_at(j), "unexpected character '" + std::string(1, s[j]) + "' after number");
        while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
      }
      i = j;
      out.push_back(std::move(t));
      continue;
    }
    if (c == '"') {
      size_t j = i + 1;
      std::string text;
      bool closed = false;
      while (j < s.size() && s[j] != '\n') {
        if (s[j] == '"') {
          closed = true;
          break;
        }
        if (s[j] == '\\' && j + 1 < s.size()) {
          const char e = s[j + 1];
          text += e == 'n' ? '\n' : (e == 't' ? '\t' : e);
          j += 2;
          continue;
        }
        text += s[j++];
      }
      if (!closed) {
        diags.error(t.loc, "unterminated string");
        i = j;
        continue;
      }
      t.kind = Tok::String;
      t.text = std::move(text);
      i = j + 1;
      out.push_back(std::move(t));
      continue;
    }
    auto two = [&](char a, char b) { return c == a && i + 1 < s.size() && s[i + 1] == b; };
    Tok k = Tok::End;
    int len = 1;
    if (two('+', '=')) k = Tok::PlusAssign, len = 2;
    else if (two('-', '=')) k = Tok::MinusAssign, len = 2;
    else if (two('*', '=')) k = Tok::StarAssign, len = 2;
    else if (two('/', '=')) k = Tok::SlashAssign, len = 2;
    else if (two('+', '+')) k = Tok::PlusPlus, len = 2;
    else if (two('-', '-')) k = Tok::MinusMinus, len = 2;
    else if (two('=', '=')) k = Tok::Eq, len = 2;
    else if (two('!', '=')) k = Tok::Ne, len = 2;
    else if (two('<', '=')) k = Tok::Le, len = 2;
    else if (two('>', '=')) k = Tok::Ge, len = 2;
    else if (two('&', '&')) k = Tok::AndAnd, len = 2;
    else if (two('|', '|')) k = Tok::OrOr, len = 2;
    else {
      switch (c) {
        case '(': k = Tok::LParen; break;
        case ')': k = Tok::RParen; break;
        case '{': k = Tok::LBrace; break;
        case '}': k = Tok::RBrace; break;
        case '[': k = Tok::LBracket; break;
        case ']': k = Tok::RBracket; break;
        case ',': k = Tok::Comma; break;
        case ';': k = Tok::Semi; break;
        case '+': k = Tok::Plus; break;
        case '-': k = Tok::Minus; break;
        case '*': k = Tok::Star; break;
        case '/': k = Tok::Slash; break;
        case '%': k = Tok::Percent; break;
        case '^': k = Tok::Caret; break;
        case '!': k = Tok::Bang; break;
        case '=': k = Tok::Assign; break;
        case '<': k = Tok::Lt; break;
        case '>': k = Tok::Gt; break;
        default: break;
      }
    }
    if (k == Tok::End) {
      const unsigned char uc = static_cast<unsigned char>(c);
      diags.error(t.loc, uc >= 32 && uc < 127 ? "unexpected character '" + std::string(1, c) + "'"
                                              : "unexpected byte " + std::to_string(int(uc)));
      ++i;
      continue;
    }
    t.kind = k;
    t.text = s.substr(i, size_t(len));
    i += size_t(len);
    out.push_back(std::move(t));
  }
  Token end;
  end.kind = Tok::End;
  end.loc = loc_at(i);
  out.push_back(end);
  return out;
}

}  // namespace felt::lang
