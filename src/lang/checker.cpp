// Type checking and resolution.
#include "lang/checker.h"

#include <algorithm>
#include <unordered_map>

#include "lang/builtins.h"
#include "lang/param_value.h"

namespace felt::lang {

namespace {

bool from_stdlib(const Loc& loc) { return loc.file && loc.file->path.rfind("<felt>/", 0) == 0; }

// The ladder level of a kind: 0 plain number/vector/matrix of float (or int), 1 field.
bool any_field(const Type& a, const Type& b) { return is_field(a.kind) || is_field(b.kind); }

Kind scalar_kind(const Type& a, const Type& b) {
  if (any_field(a, b)) return Kind::ScalarField;
  if (a.kind == Kind::Float || b.kind == Kind::Float) return Kind::Float;
  return Kind::Int;
}

}  // namespace

Type binary_result(Tok op, const Type& a, const Type& b) {
  if (a.is_error() || b.is_error()) return Kind::Error;
  if (a.array || b.array) return Kind::Error;
  const Kind ka = a.kind, kb = b.kind;
  const bool f = any_field(a, b);
  switch (op) {
    case Tok::Plus:
      if (ka == Kind::String && kb == Kind::String) return Kind::String;
      if (ka == Kind::String && is_number(kb)) return Kind::String;
      [[fallthrough]];
    case Tok::Minus:
      if (is_scalar_like(ka) && is_scalar_like(kb)) return scalar_kind(a, b);
      if (is_vector_like(ka) && is_vector_like(kb)) return f ? Kind::VectorField : Kind::Vector;
      if (is_matrix_like(ka) && is_matrix_like(kb)) return f ? Kind::MatrixField : Kind::Matrix;
      return Kind::Error;
    case Tok::Star:
      if (is_scalar_like(ka) && is_scalar_like(kb)) return scalar_kind(a, b);
      if (is_scalar_like(ka) && is_vector_like(kb)) return f ? Kind::VectorField : Kind::Vector;
      if (is_vector_like(ka) && is_scalar_like(kb)) return f ? Kind::VectorField : Kind::Vector;
      if (is_scalar_like(ka) && is_matrix_like(kb)) return f ? Kind::MatrixField : Kind::Matrix;
      if (is_matrix_like(ka) && is_scalar_like(kb)) return f ? Kind::MatrixField : Kind::Matrix;
      if (is_vector_like(ka) && is_vector_like(kb)) return f ? Kind::ScalarField : Kind::Float;
      if (is_matrix_like(ka) && is_vector_like(kb)) return f ? Kind::VectorField : Kind::Vector;
      if (is_vector_like(ka) && is_matrix_like(kb)) return f ? Kind::VectorField : Kind::Vector;
      if (is_matrix_like(ka) && is_matrix_like(kb)) return f ? Kind::MatrixField : Kind::Matrix;
      return Kind::Error;
    case Tok::Slash:
      if (!is_scalar_like(kb)) return Kind::Error;
      if (is_scalar_like(ka)) return scalar_kind(a, b);
      if (is_vector_like(ka)) return f ? Kind::VectorField : Kind::Vector;
      if (is_matrix_like(ka)) return f ? Kind::MatrixField : Kind::Matrix;
      return Kind::Error;
    case Tok::Percent: return ka == Kind::Int && kb == Kind::Int ? Type(Kind::Int) : Type(Kind::Error);
    case Tok::Caret:
      if (is_scalar_like(ka) && is_scalar_like(kb)) return f ? Kind::ScalarField : Kind::Float;
      return Kind::Error;
    case Tok::Lt:
    case Tok::Le:
    case Tok::Gt:
    case Tok::Ge: return is_number(ka) && is_number(kb) ? Type(Kind::Bool) : Type(Kind::Error);
    case Tok::Eq:
    case Tok::Ne:
      if (is_number(ka) && is_number(kb)) return Kind::Bool;
      if (ka == kb && (ka == Kind::Bool || ka == Kind::String || ka == Kind::Vector)) return Kind::Bool;
      return Kind::Error;
    case Tok::AndAnd:
    case Tok::OrOr:
      return (ka == Kind::Bool || is_number(ka)) && (kb == Kind::Bool || is_number(kb)) ? Type(Kind::Bool)
                                                                                        : Type(Kind::Error);
    default: return Kind::Error;
  }
}

namespace {

const char* op_verb(Tok op) {
  switch (op) {
    case Tok::Plus: return "add";
    case Tok::Minus: return "subtract";
    case Tok::Star: return "multiply";
    case Tok::Slash: return "divide";
    case Tok::Percent: return "take the remainder of";
    case Tok::Caret: return "raise";
    default: return "compare";
  }
}

Tok compound_op(Tok t) {
  switch (t) {
    case Tok::PlusAssign: return Tok::Plus;
    case Tok::MinusAssign: return Tok::Minus;
    case Tok::StarAssign: return Tok::Star;
    case Tok::SlashAssign: return Tok::Slash;
    default: return Tok::End;
  }
}

class Checker {
 public:
  Checker(Script& prog, Diagnostics& diags, bool host_reads_results)
      : prog_(prog), diags_(diags), host_reads_results_(host_reads_results) {}

  void run(const std::map<std::string, std::string>& overrides, const std::map<std::string, Type>& param_types) {
    for (auto& f : prog_.funcs) declare_function(f.get());
    for (auto& f : prog_.funcs) check_function(*f);
    current_ = nullptr;
    scopes_.clear();
    scopes_.emplace_back();
    for (auto& d : prog_.host_globals) declare(*d, false);
    for (auto& s : prog_.statements) check_stmt(*s);
    if (!host_reads_results_) warn_unused(scopes_.back());
    prog_.global_count = globals_;
    for (const auto& [name, value] : overrides) {
      auto it = params_.find(name);
      if (it == params_.end()) {
        std::string known;
        for (const auto& [n, d] : params_) known += (known.empty() ? "" : ", ") + n;
        diags_.error(Loc{}, "--set " + name + "=" + value + ": the script has no param '" + name + "'" +
                                (known.empty() ? std::string(" (it declares none)") : " (its params: " + known + ")") +
                                (name == "firstframe" || name == "lastframe"
                                     ? "; --frames A-B sets params firstframe and lastframe: declare them, e.g. param "
                                       "int firstframe = 1;"
                                     : ""));
        continue;
      }
      Value v;
      std::string why;
      if (!parse_param_value(it->second->type, value, v, why))
        diags_.error(Loc{}, "--set " + name + "=" + value + ": " + why + " (param '" + name + "' is a " +
                                type_name(it->second->type) + ")");
    }
    for (const auto& [name, type] : param_types) {
      auto it = params_.find(name);
      if (it == params_.end()) {
        std::string known;
        for (const auto& [n, d] : params_) known += (known.empty() ? "" : ", ") + n;
        diags_.error(Loc{}, "params: the script has no param '" + name + "'" +
                                (known.empty() ? std::string(" (it declares none)") : " (its params: " + known + ")"));
      } else if (conversion_cost(type, it->second->type) < 0 ||
                 (type.is_error() && type.array != it->second->type.array)) {
        diags_.error(Loc{}, "params: '" + name + "' is a " + type_name(it->second->type) +
                                " param; the value given is a " + type_name(type));
      }
    }
  }

 private:
  struct Var {
    Type type;
    VarRef ref;
    VarDecl* decl = nullptr;
  };
  using Scope = std::unordered_map<std::string, Var>;

  // Functions -------------------------------------------------------------------------
  void declare_function(FuncDecl* f) {
    auto& list = funcs_[f->name];
    for (auto it = list.begin(); it != list.end(); ++it) {
      const FuncDecl* g = *it;
      if (g->params.size() != f->params.size()) continue;
      bool same = true;
      for (size_t i = 0; i < f->params.size(); ++i) same &= g->params[i].type == f->params[i].type;
      if (!same) continue;
      if (from_stdlib(g->loc) && !from_stdlib(f->loc)) {  // a script may replace a library function
        list.erase(it);
        break;
      }
      diags_.error(f->loc, "function '" + f->name + "' is already defined with these parameter types at " +
                               g->loc.file->path + ":" + std::to_string(g->loc.line));
      return;
    }
    list.push_back(f);
  }

  void check_function(FuncDecl& f) {
    current_ = &f;
    scopes_.clear();
    scopes_.emplace_back();
    next_slot_ = 0;
    for (VarDecl& p : f.params) {
      if (p.type.kind == Kind::Void) diags_.error(p.type_loc, "a parameter cannot be void");
      declare(p, /*warn=*/false);
    }
    for (auto& s : f.body) check_stmt(*s);
    scopes_.clear();
    f.frame_size = next_slot_;
    current_ = nullptr;
  }

  // Scopes ----------------------------------------------------------------------------
  void declare(VarDecl& d, bool warn = true) {
    Scope& scope = scopes_.back();
    if (scope.count(d.name)) {
      diags_.error(d.loc, "'" + d.name + "' is already declared in this scope");
      return;
    }
    Var v;
    v.type = d.type;
    v.decl = &d;
    if (current_) {
      v.ref = {false, next_slot_++};
    } else {
      v.ref = {true, globals_++};
    }
    d.var = v.ref;
    if (!warn) d.used = true;
    scope[d.name] = v;
  }

  void warn_unused(const Scope& scope) {
    for (const auto& [name, v] : scope)
      if (v.decl && !v.decl->used && !v.decl->param && !from_stdlib(v.decl->loc))
        diags_.warning(v.decl->loc, "unused variable '" + name + "'");
  }

  Var* lookup(const std::string& name) {
    for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
      auto f = it->find(name);
      if (f != it->end()) return &f->second;
    }
    return nullptr;
  }

  // Statements ------------------------------------------------------------------------
  void check_block(std::vector<StmtPtr>& body) {
    scopes_.emplace_back();
    for (auto& s : body) check_stmt(*s);
    warn_unused(scopes_.back());
    scopes_.pop_back();
  }

  void check_condition(Expr& e, const char* what) {
    const Type t = check_expr(e);
    if (!t.is_error() && !(t.kind == Kind::Bool || is_number(t.kind)))
      diags_.error(e.loc, std::string("the condition of ") + what + " must be a bool or a number, not " + type_name(t));
    if (t.array) diags_.error(e.loc, std::string("the condition of ") + what + " cannot be an array");
  }

  void check_stmt(Stmt& s) {
    switch (s.k) {
      case Stmt::K::VarDecl: check_decl(*s.decl); return;
      case Stmt::K::Expr: {
        const Type t = check_expr(*s.expr);
        const Expr& e = *s.expr;
        const bool effect = e.k == Expr::K::Assign || e.k == Expr::K::IncDec;
        const bool read_by_host = host_reads_results_ && !current_ && scopes_.size() == 1;
        if (!effect && !t.is_error() && t.kind != Kind::Void && !read_by_host)
          diags_.warning(
              e.loc, e.k == Expr::K::Call ? "result of '" + e.text + "' is unused" : "result of expression is unused");
        return;
      }
      case Stmt::K::Block: check_block(s.body); return;
      case Stmt::K::If:
        check_condition(*s.expr, "'if'");
        check_branch(*s.then_branch);
        for (const auto& [condition, branch] : s.else_ifs) {
          check_condition(*condition, "'if'");
          check_branch(*branch);
        }
        if (s.else_branch) check_branch(*s.else_branch);
        return;
      case Stmt::K::While:
        check_condition(*s.expr, "'while'");
        ++loops_;
        check_branch(*s.then_branch);
        --loops_;
        return;
      case Stmt::K::For:
        scopes_.emplace_back();
        if (s.init) check_stmt(*s.init);
        if (s.expr) check_condition(*s.expr, "'for'");
        if (s.step) check_expr(*s.step);
        ++loops_;
        check_branch(*s.then_branch);
        --loops_;
        warn_unused(scopes_.back());
        scopes_.pop_back();
        return;
      case Stmt::K::Return: {
        if (!current_) {
          diags_.error(s.loc, "'return' outside a function");
          if (s.expr) check_expr(*s.expr);
          return;
        }
        if (!s.expr) {
          if (current_->result.kind != Kind::Void)
            diags_.error(s.loc, "function '" + current_->name + "' must return a " + type_name(current_->result));
          return;
        }
        const Type t = check_expr(*s.expr);
        if (current_->result.kind == Kind::Void) {
          diags_.error(s.expr->loc, "void function '" + current_->name + "' cannot return a value");
        } else if (conversion_cost(t, current_->result) < 0) {
          diags_.error(s.expr->loc, "function '" + current_->name + "' returns " + type_name(current_->result) +
                                        ", not " + type_name(t));
        }
        return;
      }
      case Stmt::K::Break:
      case Stmt::K::Continue:
        if (loops_ == 0)
          diags_.error(s.loc, std::string("'") + (s.k == Stmt::K::Break ? "break" : "continue") + "' outside a loop");
        return;
    }
  }

  // A branch that is a lone declaration gets its own scope like a block.
  void check_branch(Stmt& s) {
    if (s.k == Stmt::K::Block) {
      check_block(s.body);
      return;
    }
    scopes_.emplace_back();
    check_stmt(s);
    warn_unused(scopes_.back());
    scopes_.pop_back();
  }

  void check_decl(VarDecl& d) {
    if (d.type.kind == Kind::Void) {
      diags_.error(d.type_loc, "a variable cannot be void");
      d.type = Kind::Error;
    }
    if (d.param) {
      if (current_ || scopes_.size() > 1)
        diags_.error(d.loc, "'param' declarations must be at the top level of the script");
      if (params_.count(d.name)) diags_.error(d.loc, "param '" + d.name + "' is declared twice");
      params_[d.name] = &d;
    }
    if (d.init) {
      const Type t = check_expr(*d.init);
      if (conversion_cost(t, d.type) < 0 && !d.type.is_error())
        diags_.error(d.init->loc,
                     "cannot initialise " + type_name(d.type) + " '" + d.name + "' with a " + type_name(t));
      d.init->type = t;
    } else if (d.constructor) {
      std::vector<Type> types;
      for (auto& a : d.ctor_args) types.push_back(check_expr(*a));
      for (auto& n : d.ctor_named) types.push_back(check_expr(*n.value));
      const std::string ctor = d.type.array ? "" : type_name(d.type);
      const Builtin* b = builtins().find(ctor);
      if (!b) {
        diags_.error(d.loc, type_name(d.type) + " '" + d.name + "' cannot be constructed with arguments");
      } else {
        d.ctor = resolve_builtin(*b, d.ctor_args, d.ctor_named, types, d.loc, d.ctor_order, "constructor of " + ctor);
        if (d.ctor && conversion_cost(d.ctor->result, d.type) < 0) {
          diags_.error(d.loc, "the constructor of " + ctor + " makes a " + type_name(d.ctor->result) + ", not a " +
                                  type_name(d.type));
          d.ctor = nullptr;
        }
      }
    } else if (!d.type.array) {
      const Kind k = d.type.kind;
      if (k == Kind::Domain || k == Kind::ScalarCache || k == Kind::VectorCache || k == Kind::Camera ||
          k == Kind::Light || k == Kind::Shape || k == Kind::Particles) {
        const char* hint = k == Kind::Domain      ? "domain d(origin, lengths, orientation, dx, dy, dz)"
                           : k == Kind::Camera    ? "camera cam(eye, lookat, up, fov, width, height)"
                           : k == Kind::Light     ? "light sun = directionallight(direction, color)"
                           : k == Kind::Shape     ? "shape s = readshape(\"model.obj\")"
                           : k == Kind::Particles ? "particles p = readparticles(\"points.vdb\")"
                                                  : "scalarcache c(d)";
        diags_.error(d.loc, type_name(d.type) + " '" + d.name + "' needs constructor arguments, as in " + hint);
      }
    }
    declare(d);
  }

  // Expressions -----------------------------------------------------------------------
  Type check_expr(Expr& e) {
    e.type = check_expr_uncached(e);
    return e.type;
  }

  Type check_expr_uncached(Expr& e) {
    switch (e.k) {
      case Expr::K::Int: return Kind::Int;
      case Expr::K::Float: return Kind::Float;
      case Expr::K::Bool: return Kind::Bool;
      case Expr::K::String: return Kind::String;
      case Expr::K::Name: {
        Var* v = lookup(e.text);
        if (!v) {
          if (funcs_.count(e.text) || builtins().find(e.text))
            diags_.error(e.loc, "'" + e.text + "' is a function; call it as " + e.text + "(...)");
          else
            diags_.error(e.loc, "'" + e.text + "' is not defined" +
                                    std::string(current_ ? " (functions see only their parameters and locals)" : ""));
          // Reported once: later uses in this scope see an error-typed stand-in.
          Var stand_in;
          stand_in.type = Kind::Error;
          scopes_.back()[e.text] = stand_in;
          return Kind::Error;
        }
        if (v->decl) v->decl->used = true;
        e.var = v->ref;
        return v->type;
      }
      case Expr::K::Unary: {
        const Type t = check_expr(*e.args[0]);
        if (t.is_error()) return t;
        if (e.op == Tok::Bang) {
          if (t.array || !(t.kind == Kind::Bool || is_number(t.kind))) {
            diags_.error(e.loc, "'!' needs a bool or a number, not " + type_name(t));
            return Kind::Error;
          }
          return Kind::Bool;
        }
        if (t.array || !(is_scalar_like(t.kind) || is_vector_like(t.kind) || is_matrix_like(t.kind))) {
          diags_.error(e.loc, "cannot negate a " + type_name(t));
          return Kind::Error;
        }
        return t;
      }
      case Expr::K::Binary: return check_binary_chain(e);
      case Expr::K::Assign: return check_assign(e);
      case Expr::K::IncDec: {
        Expr& target = *e.args[0];
        const Type t = check_expr(target);
        if (t.is_error()) return t;
        if (target.k != Expr::K::Name || !(t == Type(Kind::Int) || t == Type(Kind::Float))) {
          diags_.error(e.loc, std::string(tok_name(e.op)) + " needs an int or float variable");
          return Kind::Error;
        }
        return t;
      }
      case Expr::K::Call: return check_call(e);
      case Expr::K::Index: {
        const Type a = check_expr(*e.args[0]);
        const Type i = check_expr(*e.args[1]);
        if (a.is_error() || i.is_error()) return Kind::Error;
        if (i != Type(Kind::Int)) {
          diags_.error(e.args[1]->loc, "an index must be an int, not " + type_name(i));
          return Kind::Error;
        }
        if (a.array) return a.element();
        switch (a.kind) {
          case Kind::Vector: return Kind::Float;
          case Kind::VectorField: return Kind::ScalarField;
          case Kind::Matrix: return Kind::Vector;
          case Kind::MatrixField: return Kind::VectorField;
          default: diags_.error(e.loc, "cannot index a " + type_name(a)); return Kind::Error;
        }
      }
      case Expr::K::Tuple: {
        std::vector<Type> ts;
        bool err = false;
        for (auto& x : e.args) {
          ts.push_back(check_expr(*x));
          err |= ts.back().is_error();
        }
        if (err) return Kind::Error;
        if (ts.size() != 3) {
          diags_.error(e.loc, "a tuple must have 3 elements (a vector, or a matrix of 3 rows), not " +
                                  std::to_string(ts.size()));
          return Kind::Error;
        }
        bool scalars = true, vectors = true, field = false;
        for (const Type& t : ts) {
          scalars &= !t.array && is_scalar_like(t.kind);
          vectors &= !t.array && is_vector_like(t.kind);
          field |= is_field(t.kind);
        }
        if (scalars) return field ? Kind::VectorField : Kind::Vector;
        if (vectors) return field ? Kind::MatrixField : Kind::Matrix;
        diags_.error(e.loc, "a tuple needs three numbers (a vector) or three vectors (a matrix)");
        return Kind::Error;
      }
    }
    return Kind::Error;
  }

  // `a + b - c ...` parses left-deep; its left spine is walked with a loop, so a chain
  // of 10^5 terms is checked without recursion proportional to its length.
  Type check_binary_chain(Expr& top) {
    const std::vector<Expr*> spine = left_spine(top);
    Type a = check_expr(*spine.back()->args[0]);
    for (auto it = spine.rbegin(); it != spine.rend(); ++it) {
      Expr& e = **it;
      const Type b = check_expr(*e.args[1]);
      e.type = a.is_error() || b.is_error() ? Type(Kind::Error) : binary_type(e, a, b);
      a = e.type;
    }
    return a;
  }

  Type binary_type(const Expr& e, const Type& a, const Type& b) {
    const Type r = binary_result(e.op, a, b);
    if (r.is_error()) {
      if (e.op == Tok::Caret)
        diags_.error(e.loc, "'^' raises a number or scalarfield to a power; cannot raise " + type_name(a) + " to " +
                                type_name(b));
      else
        diags_.error(e.loc, std::string("cannot ") + op_verb(e.op) + " " + type_name(a) + " and " + type_name(b) +
                                " with " + tok_name(e.op));
    }
    return r;
  }

  Type check_assign(Expr& e) {
    Expr& target = *e.args[0];
    const Type value = check_expr(*e.args[1]);
    Type t;
    if (target.k == Expr::K::Index) {
      const Type arr = check_expr(*target.args[0]);
      const Type idx = check_expr(*target.args[1]);
      if (arr.is_error() || idx.is_error()) return Kind::Error;
      if (!arr.array || target.args[0]->k != Expr::K::Name) {
        diags_.error(target.loc, "only elements of array variables can be assigned, not of a " + type_name(arr));
        return Kind::Error;
      }
      if (idx != Type(Kind::Int)) {
        diags_.error(target.args[1]->loc, "an index must be an int, not " + type_name(idx));
        return Kind::Error;
      }
      t = arr.element();
      target.type = t;
    } else {
      t = check_expr(target);
    }
    if (t.is_error() || value.is_error()) return Kind::Error;
    Type result = value;
    if (e.op != Tok::Assign) {
      result = binary_result(compound_op(e.op), t, value);
      if (result.is_error()) {
        diags_.error(e.loc, std::string("cannot ") + op_verb(compound_op(e.op)) + " " + type_name(t) + " and " +
                                type_name(value) + " with " + tok_name(e.op));
        return Kind::Error;
      }
    }
    if (conversion_cost(result, t) < 0) {
      diags_.error(e.loc, "cannot assign a " + type_name(result) + " to " + type_name(t) +
                              (target.k == Expr::K::Name ? " '" + target.text + "'" : std::string(" element")));
      return Kind::Error;
    }
    return t;
  }

  // The registry's overload resolution, reported at the call.
  const Overload* resolve_builtin(const Builtin& b, const std::vector<ExprPtr>& args,
                                  const std::vector<NamedArg>& named, const std::vector<Type>& types, const Loc& loc,
                                  std::vector<int>& order, const std::string& what) {
    std::vector<std::pair<std::string, Type>> named_types;
    for (size_t k = 0; k < named.size(); ++k) named_types.emplace_back(named[k].name, types[args.size() + k]);
    const std::vector<Type> positional(types.begin(), types.begin() + std::ptrdiff_t(args.size()));
    std::string why;
    const Overload* best = resolve_overload(b, positional, named_types, order, why, what);
    for (const Type& t : types)
      if (t.is_error()) return best;  // already reported
    if (!best) diags_.error(loc, why);
    return best;
  }

  Type check_call(Expr& e) {
    std::vector<Type> types;
    for (auto& a : e.args) types.push_back(check_expr(*a));
    for (auto& n : e.named) types.push_back(check_expr(*n.value));
    // User functions (including the FELT standard library) first.
    auto uf = funcs_.find(e.text);
    const Builtin* b = builtins().find(e.text);
    if (uf != funcs_.end()) {
      const FuncDecl* best = nullptr;
      int best_cost = 1 << 30;
      for (const FuncDecl* f : uf->second) {
        if (f->params.size() != e.args.size() || !e.named.empty()) continue;
        int cost = 0;
        bool ok = true;
        for (size_t i = 0; i < e.args.size() && ok; ++i) {
          const int c = conversion_cost(types[i], f->params[i].type);
          ok = c >= 0;
          cost += c;
        }
        if (ok && cost < best_cost) {
          best = f;
          best_cost = cost;
        }
      }
      if (best) {
        e.func = best;
        return best->result;
      }
      if (!b) {
        for (const Type& t : types)
          if (t.is_error()) return Kind::Error;
        std::string got, cands;
        for (size_t i = 0; i < types.size(); ++i) got += (i ? ", " : "") + type_name(types[i]);
        for (const FuncDecl* f : uf->second) {
          cands += "\n    " + type_name(f->result) + " " + f->name + "(";
          for (size_t i = 0; i < f->params.size(); ++i)
            cands += (i ? ", " : "") + type_name(f->params[i].type) + " " + f->params[i].name;
          cands += ")";
        }
        diags_.error(e.loc, "no function '" + e.text + "' takes (" + got + "); candidates are:" + cands);
        return Kind::Error;
      }
    }
    if (!b) {
      diags_.error(e.loc, "unknown function '" + e.text + "'");
      return Kind::Error;
    }
    e.overload = resolve_builtin(*b, e.args, e.named, types, e.loc, e.arg_order, "overload of '" + e.text + "'");
    if (!e.overload) return Kind::Error;
    if (e.overload->variadic) {
      e.arg_order.clear();
      for (size_t i = 0; i < types.size(); ++i) e.arg_order.push_back(int(i));
    }
    return e.overload->result;
  }

  Script& prog_;
  Diagnostics& diags_;
  bool host_reads_results_;  // no warnings for unused top-level variables and results
  std::unordered_map<std::string, std::vector<FuncDecl*>> funcs_;
  std::map<std::string, VarDecl*> params_;
  std::vector<Scope> scopes_;
  FuncDecl* current_ = nullptr;
  int next_slot_ = 0;
  int globals_ = 0;
  int loops_ = 0;
};

}  // namespace

void check_script(Script& prog, Diagnostics& diags, const std::map<std::string, std::string>& overrides,
                  const std::map<std::string, Type>& param_types, bool host_reads_results) {
  Checker(prog, diags, host_reads_results).run(overrides, param_types);
}

}  // namespace felt::lang
