// Recursive-descent parser; each parse function starts with its grammar rule.
#include "lang/parser.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>

#include "lang/lexer.h"
#include "lang/stdlib.h"
#include "util/input_file.h"

namespace felt::lang {

namespace {

struct SyntaxError {};  // unwinds to the statement level after a diagnostic

class Parser {
 public:
  Parser(Script& prog, Diagnostics& diags, const FileReader& reader) : prog_(prog), diags_(diags), reader_(reader) {}

  // file := { include | funcdecl | statement }
  void parse_file(const std::string& path, const std::string& text, const Loc& included_from) {
    if (std::find(stack_.begin(), stack_.end(), path) != stack_.end()) {
      std::string chain;
      for (const std::string& p : stack_) chain += p + " -> ";
      diags_.error(included_from, "include cycle: " + chain + path);
      return;
    }
    if (!done_.insert(path).second) return;  // included before: once is enough
    prog_.files.push_back(std::make_unique<SourceFile>(path, text));
    const SourceFile& file = *prog_.files.back();
    std::vector<Token> saved_toks = std::move(toks_);
    const size_t saved_pos = pos_;
    const int errors_before = diags_.error_count();
    toks_ = lex(file, diags_);
    pos_ = 0;
    // A lexical error would only cascade into syntax errors: report it alone.
    if (diags_.error_count() > errors_before) toks_.erase(toks_.begin(), toks_.end() - 1);
    stack_.push_back(path);
    while (!at(Tok::End)) {
      try {
        if (at(Tok::KwInclude)) {
          parse_include(file);
        } else if (at(Tok::KwFunc)) {
          prog_.funcs.push_back(parse_func());
        } else {
          prog_.statements.push_back(parse_statement());
        }
      } catch (const SyntaxError&) { synchronize(); }
    }
    stack_.pop_back();
    toks_ = std::move(saved_toks);
    pos_ = saved_pos;
  }

 private:
  const Token& peek(size_t ahead = 0) const { return toks_[std::min(pos_ + ahead, toks_.size() - 1)]; }
  bool at(Tok k) const { return peek().kind == k; }
  Token advance() {
    Token t = peek();
    if (pos_ < toks_.size() - 1) ++pos_;
    return t;
  }
  bool accept(Tok k) {
    if (!at(k)) return false;
    advance();
    return true;
  }
  [[noreturn]] void fail(const Loc& loc, const std::string& message) {
    diags_.error(loc, message);
    throw SyntaxError{};
  }
  std::string describe(const Token& t) const {
    switch (t.kind) {
      case Tok::Ident: return "'" + t.text + "'";
      case Tok::Int:
      case Tok::Float: return "number " + t.text;
      case Tok::String: return "string \"" + t.text + "\"";
      default: return tok_name(t.kind);
    }
  }
  Token expect(Tok k, const char* context) {
    if (!at(k))
      fail(peek().loc, std::string("expected ") + tok_name(k) + " " + context + ", found " + describe(peek()));
    return advance();
  }
  // Skips to just past the next ';' or to a '}' / start of a declaration, so one mistake
  // gives one error.
  void synchronize() {
    int depth = 0;
    while (!at(Tok::End)) {
      if (at(Tok::LBrace)) ++depth;
      if (at(Tok::RBrace)) {
        if (depth == 0) {
          advance();
          return;
        }
        --depth;
      }
      if (at(Tok::Semi) && depth == 0) {
        advance();
        return;
      }
      if (depth == 0 && (at(Tok::KwFunc) || at(Tok::KwInclude))) return;
      advance();
    }
  }

  bool is_type_name(const Token& t) const {
    Kind k;
    return t.kind == Tok::Ident && parse_type_name(t.text, k);
  }
  // A declaration starts with a type followed by a name (or by [] and a name).
  bool at_declaration() const {
    if (at(Tok::KwParam)) return true;
    if (!is_type_name(peek())) return false;
    if (peek(1).kind == Tok::Ident) return true;
    return peek(1).kind == Tok::LBracket && peek(2).kind == Tok::RBracket;
  }

  // type := TYPENAME [ '[' ']' ]
  Type parse_type() {
    const Token t = advance();
    Kind k;
    if (t.kind != Tok::Ident || !parse_type_name(t.text, k)) fail(t.loc, "expected a type, found " + describe(t));
    Type type(k);
    if (accept(Tok::LBracket)) {
      expect(Tok::RBracket, "after '[' in an array type");
      type.array = true;
    }
    return type;
  }

  // include := 'include' STRING [';']
  void parse_include(const SourceFile& file) {
    const Token kw = advance();
    const Token name = expect(Tok::String, "after 'include'");
    accept(Tok::Semi);
    std::string path = name.text;
    if (path.empty() || path[0] != '/') {
      const size_t slash = file.path.find_last_of('/');
      if (slash != std::string::npos) path = file.path.substr(0, slash + 1) + path;
    }
    if (const std::string* lib = stdlib_source(name.text)) {
      parse_file("<felt>/" + name.text, *lib, kw.loc);
      return;
    }
    const auto text = reader_(path);
    if (!text) {
      const std::string why = unreadable_reason(path, uint64_t(64) << 20);
      diags_.error(name.loc, "cannot read included file '" + path + "'" + (why.empty() ? "" : ": " + why));
      return;
    }
    parse_file(path, *text, name.loc);
  }

  // funcdecl := 'func' type IDENT '(' [ type IDENT { ',' type IDENT } ] ')' block
  std::unique_ptr<FuncDecl> parse_func() {
    advance();
    auto f = std::make_unique<FuncDecl>();
    f->result = parse_type();
    const Token name = expect(Tok::Ident, "as the function name");
    f->name = name.text;
    f->loc = name.loc;
    expect(Tok::LParen, "after the function name");
    if (!at(Tok::RParen)) {
      do {
        VarDecl p;
        p.type_loc = peek().loc;
        p.type = parse_type();
        const Token pn = expect(Tok::Ident, "as a parameter name");
        p.name = pn.text;
        p.loc = pn.loc;
        f->params.push_back(std::move(p));
      } while (accept(Tok::Comma));
    }
    expect(Tok::RParen, "after the parameters");
    if (!at(Tok::LBrace)) fail(peek().loc, "expected '{' to begin the body of '" + f->name + "'");
    StmtPtr body = parse_block();
    f->body = std::move(body->body);
    return f;
  }

  // block := '{' { statement } '}'
  StmtPtr parse_block() {
    const Token open = expect(Tok::LBrace, "");
    auto s = std::make_unique<Stmt>(Stmt::K::Block, open.loc);
    while (!at(Tok::RBrace)) {
      if (at(Tok::End)) fail(open.loc, "unclosed '{'");
      try {
        s->body.push_back(parse_statement());
      } catch (const SyntaxError&) { synchronize_in_block(); }
    }
    advance();
    return s;
  }
  void synchronize_in_block() {
    int depth = 0;
    while (!at(Tok::End)) {
      if (at(Tok::LBrace)) ++depth;
      if (at(Tok::RBrace)) {
        if (depth == 0) return;  // the enclosing block's '}'
        --depth;
      }
      if (at(Tok::Semi) && depth == 0) {
        advance();
        return;
      }
      advance();
    }
  }

  // vardecl := [ 'param' ] type IDENT ( '=' expr | '(' args ')' | ) ';'
  StmtPtr parse_declaration(bool need_semi = true) {
    const Loc start = peek().loc;
    auto d = std::make_unique<VarDecl>();
    d->param = accept(Tok::KwParam);
    d->type_loc = peek().loc;
    d->type = parse_type();
    const Token name = expect(Tok::Ident, "as the variable name");
    d->name = name.text;
    d->loc = name.loc;
    if (accept(Tok::Assign)) {
      d->init = parse_expr();
    } else if (at(Tok::LParen)) {
      advance();
      d->constructor = true;
      parse_arguments(d->ctor_args, d->ctor_named);
    }
    if (d->param && !d->init) fail(d->loc, "param '" + d->name + "' needs a default value");
    if (need_semi) expect(Tok::Semi, "after the declaration");
    auto s = std::make_unique<Stmt>(Stmt::K::VarDecl, start);
    s->decl = std::move(d);
    return s;
  }

  // statement := vardecl | block | if | for | while | return | break | continue | expr ';'
  StmtPtr parse_statement() {
    const Loc loc = peek().loc;
    Nest nest(*this, loc);
    if (at(Tok::LBrace)) return parse_block();
    if (at_declaration()) return parse_declaration();
    if (accept(Tok::KwIf)) {
      // if := 'if' '(' expr ')' statement { 'else' 'if' '(' expr ')' statement } [ 'else' statement ]
      auto s = std::make_unique<Stmt>(Stmt::K::If, loc);
      expect(Tok::LParen, "after 'if'");
      s->expr = parse_expr();
      expect(Tok::RParen, "after the condition");
      s->then_branch = parse_statement();
      while (accept(Tok::KwElse)) {
        if (!accept(Tok::KwIf)) {
          s->else_branch = parse_statement();
          break;
        }
        expect(Tok::LParen, "after 'if'");
        ExprPtr condition = parse_expr();
        expect(Tok::RParen, "after the condition");
        s->else_ifs.emplace_back(std::move(condition), parse_statement());
      }
      return s;
    }
    if (accept(Tok::KwWhile)) {
      // while := 'while' '(' expr ')' statement
      auto s = std::make_unique<Stmt>(Stmt::K::While, loc);
      expect(Tok::LParen, "after 'while'");
      s->expr = parse_expr();
      expect(Tok::RParen, "after the condition");
      s->then_branch = parse_statement();
      return s;
    }
    if (accept(Tok::KwFor)) {
      // for := 'for' '(' [ vardecl | expr ] ';' [ expr ] ';' [ expr ] ')' statement
      auto s = std::make_unique<Stmt>(Stmt::K::For, loc);
      expect(Tok::LParen, "after 'for'");
      if (at_declaration()) {
        s->init = parse_declaration(false);
      } else if (!at(Tok::Semi)) {
        auto e = std::make_unique<Stmt>(Stmt::K::Expr, peek().loc);
        e->expr = parse_expr();
        s->init = std::move(e);
      }
      expect(Tok::Semi, "after the loop initialiser");
      if (!at(Tok::Semi)) s->expr = parse_expr();
      expect(Tok::Semi, "after the loop condition");
      if (!at(Tok::RParen)) s->step = parse_expr();
      expect(Tok::RParen, "after the loop step");
      s->then_branch = parse_statement();
      return s;
    }
    if (accept(Tok::KwReturn)) {
      auto s = std::make_unique<Stmt>(Stmt::K::Return, loc);
      if (!at(Tok::Semi)) s->expr = parse_expr();
      expect(Tok::Semi, "after 'return'");
      return s;
    }
    if (accept(Tok::KwBreak)) {
      expect(Tok::Semi, "after 'break'");
      return std::make_unique<Stmt>(Stmt::K::Break, loc);
    }
    if (accept(Tok::KwContinue)) {
      expect(Tok::Semi, "after 'continue'");
      return std::make_unique<Stmt>(Stmt::K::Continue, loc);
    }
    if (at(Tok::KwFunc)) fail(loc, "functions can only be declared at the top level");
    if (at(Tok::KwInclude)) fail(loc, "'include' can only appear at the top level");
    auto s = std::make_unique<Stmt>(Stmt::K::Expr, loc);
    s->expr = parse_expr();
    expect(Tok::Semi, "after the expression");
    return s;
  }

  // Recursion guard: absurdly nested input gets an error, not a stack overflow.
  struct Nest {
    Parser& p;
    explicit Nest(Parser& parser, const Loc& loc) : p(parser) {
      if (++p.depth_ > kMaxNesting) {
        --p.depth_;  // no destructor runs for a constructor that throws
        p.fail(loc, "nested too deeply (more than " + std::to_string(kMaxNesting) + " levels)");
      }
    }
    ~Nest() { --p.depth_; }
  };
  static constexpr int kMaxNesting = 200;

  // expr := assignment
  ExprPtr parse_expr() {
    Nest nest(*this, peek().loc);
    return parse_assignment();
  }

  // assignment := logic_or [ ('=' | '+=' | '-=' | '*=' | '/=') assignment ]
  // Right-associative: `a = b = c` is a = (b = c). Targets are gathered in a loop and the
  // nodes built innermost first, so a long chain needs no recursion.
  ExprPtr parse_assignment() {
    std::vector<std::pair<ExprPtr, Token>> targets;
    ExprPtr rhs = parse_binary(0);
    while (at(Tok::Assign) || at(Tok::PlusAssign) || at(Tok::MinusAssign) || at(Tok::StarAssign) ||
           at(Tok::SlashAssign)) {
      const Token op = advance();
      if (rhs->k != Expr::K::Name && rhs->k != Expr::K::Index)
        fail(op.loc, "the left side of " + std::string(tok_name(op.kind)) + " must be a variable or an array element");
      if (targets.size() == size_t(kMaxNesting))
        fail(op.loc, "too many chained assignments (more than " + std::to_string(kMaxNesting) + ")");
      targets.emplace_back(std::move(rhs), op);
      rhs = parse_binary(0);
    }
    while (!targets.empty()) {
      auto [target, op] = std::move(targets.back());
      targets.pop_back();
      auto e = std::make_unique<Expr>(Expr::K::Assign, op.loc);
      e->op = op.kind;
      e->args.push_back(std::move(target));
      e->args.push_back(std::move(rhs));
      rhs = std::move(e);
    }
    return rhs;
  }

  static int precedence(Tok t) {
    switch (t) {
      case Tok::OrOr: return 1;
      case Tok::AndAnd: return 2;
      case Tok::Eq:
      case Tok::Ne: return 3;
      case Tok::Lt:
      case Tok::Le:
      case Tok::Gt:
      case Tok::Ge: return 4;
      case Tok::Plus:
      case Tok::Minus: return 5;
      case Tok::Star:
      case Tok::Slash:
      case Tok::Percent: return 6;
      default: return -1;
    }
  }

  // binary := unary { op binary }   (precedence climbing: || && == < + *)
  ExprPtr parse_binary(int min_prec) {
    ExprPtr lhs = parse_unary();
    for (;;) {
      const int p = precedence(peek().kind);
      if (p < 0 || p < min_prec) break;
      const Token op = advance();
      ExprPtr rhs = parse_binary(p + 1);
      auto e = std::make_unique<Expr>(Expr::K::Binary, op.loc);
      e->op = op.kind;
      e->args.push_back(std::move(lhs));
      e->args.push_back(std::move(rhs));
      lhs = std::move(e);
    }
    return lhs;
  }

  // unary := ('-' | '+' | '!' | '++' | '--') unary | power
  ExprPtr parse_unary() {
    Nest nest(*this, peek().loc);
    if (at(Tok::Minus) || at(Tok::Bang) || at(Tok::Plus)) {
      const Token op = advance();
      ExprPtr operand = parse_unary();
      if (op.kind == Tok::Plus) return operand;
      auto e = std::make_unique<Expr>(Expr::K::Unary, op.loc);
      e->op = op.kind;
      e->args.push_back(std::move(operand));
      return e;
    }
    if (at(Tok::PlusPlus) || at(Tok::MinusMinus)) {
      const Token op = advance();
      auto e = std::make_unique<Expr>(Expr::K::IncDec, op.loc);
      e->op = op.kind;
      e->prefix = true;
      e->args.push_back(parse_unary());
      return e;
    }
    return parse_power();
  }

  // power := postfix [ '^' unary ]   (right-associative, binds tighter than unary minus)
  ExprPtr parse_power() {
    ExprPtr base = parse_postfix();
    if (at(Tok::Caret)) {
      const Token op = advance();
      auto e = std::make_unique<Expr>(Expr::K::Binary, op.loc);
      e->op = Tok::Caret;
      e->args.push_back(std::move(base));
      e->args.push_back(parse_unary());
      return e;
    }
    return base;
  }

  // postfix := primary { '[' expr ']' | '++' | '--' }
  ExprPtr parse_postfix() {
    ExprPtr e = parse_primary();
    for (;;) {
      if (at(Tok::LBracket)) {
        const Token open = advance();
        auto idx = std::make_unique<Expr>(Expr::K::Index, open.loc);
        idx->args.push_back(std::move(e));
        idx->args.push_back(parse_expr());
        expect(Tok::RBracket, "after the index");
        e = std::move(idx);
      } else if (at(Tok::PlusPlus) || at(Tok::MinusMinus)) {
        const Token op = advance();
        auto inc = std::make_unique<Expr>(Expr::K::IncDec, op.loc);
        inc->op = op.kind;
        inc->args.push_back(std::move(e));
        e = std::move(inc);
      } else {
        return e;
      }
    }
  }

  // primary := INT | FLOAT | STRING | 'true' | 'false' | IDENT [ '(' args ')' ]
  //          | '(' expr { ',' expr } ')'
  ExprPtr parse_primary() {
    const Token t = peek();
    switch (t.kind) {
      case Tok::Int: {
        advance();
        auto e = std::make_unique<Expr>(Expr::K::Int, t.loc);
        errno = 0;
        const long long v = std::strtoll(t.text.c_str(), nullptr, 10);
        if (errno == ERANGE) fail(t.loc, "integer " + t.text + " is too large");
        e->ival = v;
        e->text = t.text;
        return e;
      }
      case Tok::Float: {
        advance();
        auto e = std::make_unique<Expr>(Expr::K::Float, t.loc);
        // Rounded once, to the float32 every FELT float is.
        e->fval = std::strtof(t.text.c_str(), nullptr);
        if (!std::isfinite(e->fval))
          fail(t.loc, "number " + t.text + " is too large for a float (at most about 3.4e38)");
        e->text = t.text;
        return e;
      }
      case Tok::String: {
        advance();
        auto e = std::make_unique<Expr>(Expr::K::String, t.loc);
        e->text = t.text;
        return e;
      }
      case Tok::KwTrue:
      case Tok::KwFalse: {
        advance();
        auto e = std::make_unique<Expr>(Expr::K::Bool, t.loc);
        e->bval = t.kind == Tok::KwTrue;
        return e;
      }
      case Tok::Ident: {
        advance();
        if (at(Tok::LParen)) return parse_call(t);
        auto e = std::make_unique<Expr>(Expr::K::Name, t.loc);
        e->text = t.text;
        return e;
      }
      case Tok::LParen: {
        advance();
        ExprPtr first = parse_expr();
        if (!at(Tok::Comma)) {
          expect(Tok::RParen, "to close '('");
          return first;
        }
        auto tup = std::make_unique<Expr>(Expr::K::Tuple, t.loc);
        tup->args.push_back(std::move(first));
        while (accept(Tok::Comma)) tup->args.push_back(parse_expr());
        expect(Tok::RParen, "to close the tuple");
        return tup;
      }
      default: fail(t.loc, "expected an expression, found " + describe(t));
    }
  }

  // call := IDENT '(' [ arg { ',' arg } ] ')' ; arg := [ IDENT '=' ] expr
  ExprPtr parse_call(const Token& name) {
    advance();  // (
    auto e = std::make_unique<Expr>(Expr::K::Call, name.loc);
    e->text = name.text;
    parse_arguments(e->args, e->named);
    return e;
  }

  // args := [ arg { ',' arg } ] ')' ; arg := [ IDENT '=' ] expr   (after the '(')
  void parse_arguments(std::vector<ExprPtr>& args, std::vector<NamedArg>& named) {
    if (!at(Tok::RParen)) {
      do {
        if (at(Tok::Ident) && peek(1).kind == Tok::Assign) {
          const Token n = advance();
          advance();
          named.push_back({n.text, n.loc, parse_expr()});
        } else {
          if (!named.empty()) fail(peek().loc, "positional arguments must come before named ones");
          args.push_back(parse_expr());
        }
      } while (accept(Tok::Comma));
    }
    expect(Tok::RParen, "to close the argument list");
  }

  Script& prog_;
  Diagnostics& diags_;
  const FileReader& reader_;
  std::vector<Token> toks_;
  size_t pos_ = 0;
  int depth_ = 0;
  std::vector<std::string> stack_;
  std::set<std::string> done_;
};

}  // namespace

Script parse_script(const std::string& path, const std::string& text, Diagnostics& diags, const FileReader& reader,
                    bool with_prelude) {
  Script prog;
  Parser parser(prog, diags, reader);
  if (with_prelude) {
    for (const auto& [name, source] : stdlib_files()) parser.parse_file("<felt>/" + name, source, Loc{});
  }
  parser.parse_file(path, text, Loc{});
  return prog;
}

}  // namespace felt::lang
