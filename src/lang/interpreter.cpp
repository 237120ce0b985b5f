// Tree-walking evaluation of the checked AST.
#include "lang/interpreter.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "field/scalar_ops.h"
#include "lang/builtins.h"
#include "lang/checker.h"
#include "lang/param_value.h"
#include "util/cancel.h"
#include "util/error.h"
#include "util/large_stack.h"
#include "util/memory_limit.h"

namespace felt::lang {

namespace {

enum class Flow { Normal, Break, Continue, Return };

Value default_value(const Type& t) {
  if (t.array) return std::make_shared<Array>(t.kind);
  switch (t.kind) {
    case Kind::Int: return int64_t(0);
    case Kind::Float: return 0.0;
    case Kind::Bool: return false;
    case Kind::String: return std::string();
    case Kind::Vector: return Vec3();
    case Kind::Matrix: return Mat3();
    case Kind::ScalarField: return Field(0.0f);
    case Kind::VectorField: return Field(Vec3());
    case Kind::MatrixField: return Field(Mat3());
    default: return Value();
  }
}

[[noreturn]] void fail(const Loc& loc, const std::string& message) { throw ScriptError{loc, message}; }

Field to_field(const Value& v) { return convert(v, Type(Kind::Error), Type(Kind::ScalarField)).as_field(); }

class Interpreter {
 public:
  Interpreter(const Script& prog, const RunOptions& opt)
      : prog_(prog), opt_(opt), globals_(size_t(prog.global_count)) {}

  void run() {
    frame_ = &globals_;
    for (const auto& d : prog_.host_globals) {
      const TypedValue& hv = opt_.host_values.at(d->name);
      slot(d->var) = convert(hv.value, hv.type, d->type);
    }
    for (const auto& s : prog_.statements) {
      if (exec(*s) != Flow::Normal) break;
    }
    if (opt_.variables)
      for (const auto& s : prog_.statements)
        if (s->k == Stmt::K::VarDecl) (*opt_.variables)[s->decl->name] = {slot(s->decl->var), s->decl->type};
  }

 private:
  Value& slot(const VarRef& r) { return r.global ? globals_[size_t(r.slot)] : (*frame_)[size_t(r.slot)]; }

  // Statements ------------------------------------------------------------------------
  Flow exec_body(const std::vector<StmtPtr>& body) {
    for (const auto& s : body) {
      const Flow f = exec(*s);
      if (f != Flow::Normal) return f;
    }
    return Flow::Normal;
  }

  bool truth(const Expr& e) { return truth(eval(e)); }
  static bool truth(const Value& v) {
    if (auto* b = std::get_if<bool>(&v.v)) return *b;
    return v.as_float() != 0;
  }

  // Errors of the engine under an operator (a field built past the node budget, say)
  // point at their statement; builtins' errors already point at their call.
  Flow exec(const Stmt& s) {
    try {
      return exec_unguarded(s);
    } catch (const Error& err) { fail(s.loc, err.what()); } catch (const std::bad_alloc&) {
      fail(s.loc, "out of memory (FELT_MEMORY_LIMIT bounds what FELT allocates)");
    }
  }

  Flow exec_unguarded(const Stmt& s) {
    ++steps_;
    if (opt_.max_steps && steps_ > opt_.max_steps)
      fail(s.loc, "stopped after " + std::to_string(opt_.max_steps) + " statements (the step limit)");
    if (steps_ % 256 == 0) poll_cancel();  // the time limit and interrupts (util/cancel.h)
    switch (s.k) {
      case Stmt::K::VarDecl: declare(*s.decl); return Flow::Normal;
      case Stmt::K::Expr: {
        Value v = eval(*s.expr);
        if (opt_.last_value && frame_ == &globals_) *opt_.last_value = {std::move(v), s.expr->type};
        return Flow::Normal;
      }
      case Stmt::K::Block: return exec_body(s.body);
      case Stmt::K::If:
        if (truth(*s.expr)) return exec(*s.then_branch);
        for (const auto& [condition, branch] : s.else_ifs)
          if (truth(*condition)) return exec(*branch);
        if (s.else_branch) return exec(*s.else_branch);
        return Flow::Normal;
      case Stmt::K::While:
        while (truth(*s.expr)) {
          const Flow f = exec(*s.then_branch);
          if (f == Flow::Break) break;
          if (f == Flow::Return) return f;
        }
        return Flow::Normal;
      case Stmt::K::For:
        if (s.init) exec(*s.init);
        while (!s.expr || truth(*s.expr)) {
          const Flow f = exec(*s.then_branch);
          if (f == Flow::Break) break;
          if (f == Flow::Return) return f;
          if (s.step) eval(*s.step);
        }
        return Flow::Normal;
      case Stmt::K::Return:
        return_value_ = s.expr ? eval(*s.expr) : Value();
        return_type_ = s.expr ? s.expr->type : Type();
        return Flow::Return;
      case Stmt::K::Break: return Flow::Break;
      case Stmt::K::Continue: return Flow::Continue;
    }
    return Flow::Normal;
  }

  void declare(const VarDecl& d) {
    Value v;
    if (d.param) {
      auto it = opt_.overrides.find(d.name);
      auto given = opt_.param_values.find(d.name);
      v = given != opt_.param_values.end() ? convert(given->second.value, given->second.type, d.type)
          : it != opt_.overrides.end()     ? parse_override(d, it->second)
                                           : convert(eval(*d.init), d.init->type, d.type);
    } else if (d.init) {
      v = convert(eval(*d.init), d.init->type, d.type);
    } else if (d.constructor) {
      std::vector<Type> types;
      for (const auto& a : d.ctor_args) types.push_back(a->type);
      for (const auto& n : d.ctor_named) types.push_back(n.value->type);
      v = call_builtin(type_name(d.type), *d.ctor, d.ctor_args, d.ctor_named, d.ctor_order, types, d.loc);
    } else {
      v = default_value(d.type);
    }
    slot(d.var) = std::move(v);
  }

  Value parse_override(const VarDecl& d, const std::string& text) {
    Value v;
    std::string why;
    if (!parse_param_value(d.type, text, v, why))  // the checker validated it; kept for safety
      fail(d.loc, "--set " + d.name + "=" + text + ": " + why);
    return v;
  }

  // Expressions -----------------------------------------------------------------------
  Value eval(const Expr& e) {
    switch (e.k) {
      case Expr::K::Int: return e.ival;
      case Expr::K::Float: return e.fval;
      case Expr::K::Bool: return e.bval;
      case Expr::K::String: return e.text;
      case Expr::K::Name: return slot(e.var);
      case Expr::K::Unary: {
        const Value v = eval(*e.args[0]);
        const Type& t = e.args[0]->type;
        if (e.op == Tok::Bang) {
          if (auto* b = std::get_if<bool>(&v.v)) return !*b;
          return v.as_float() == 0;
        }
        switch (t.kind) {
          case Kind::Int: return -v.as_int();
          case Kind::Float: return -v.as_float();
          case Kind::Vector: return -v.as_vector();
          case Kind::Matrix: return -1.0f * v.as_matrix();
          default: return -v.as_field();
        }
      }
      case Expr::K::Binary: return eval_binary_chain(e);
      case Expr::K::Assign: return assign(e);
      case Expr::K::IncDec: {
        Value& v = slot(e.args[0]->var);
        const Value old = v;
        const int d = e.op == Tok::PlusPlus ? 1 : -1;
        if (e.type.kind == Kind::Int) v = old.as_int() + d;
        else v = old.as_float() + d;
        return e.prefix ? v : old;
      }
      case Expr::K::Call: return call(e);
      case Expr::K::Index: {
        const Value a = eval(*e.args[0]);
        const int64_t i = eval(*e.args[1]).as_int();
        const Type& t = e.args[0]->type;
        if (t.array) {
          const Array& arr = *a.as_array();
          if (i < 0 || size_t(i) >= arr.size())
            fail(e.loc, "index " + std::to_string(i) + " is out of range for an array of " +
                            std::to_string(arr.size()) + " elements");
          return arr[size_t(i)];
        }
        if (i < 0 || i > 2) fail(e.loc, "index " + std::to_string(i) + " is not 0, 1 or 2");
        switch (t.kind) {
          case Kind::Vector: return a.as_vector()[int(i)];
          case Kind::Matrix: return a.as_matrix().row(int(i));
          case Kind::VectorField: return component(a.as_field(), int(i));
          default: return row(a.as_field(), int(i));
        }
      }
      case Expr::K::Tuple: {
        Value v[3];
        for (int i = 0; i < 3; ++i) v[i] = eval(*e.args[size_t(i)]);
        if (e.type.kind == Kind::Vector)
          return Vec3(float(v[0].as_float()), float(v[1].as_float()), float(v[2].as_float()));
        if (e.type.kind == Kind::Matrix) return Mat3::from_rows(v[0].as_vector(), v[1].as_vector(), v[2].as_vector());
        Field f[3];
        for (int i = 0; i < 3; ++i) f[i] = to_field(v[i]);
        if (e.type.kind == Kind::VectorField) return make_vector(f[0], f[1], f[2]);
        return make_matrix(f[0], f[1], f[2]);
      }
    }
    return {};
  }

  // The left spine of a chain runs in a loop (see check_binary_chain); && and || still
  // short-circuit: a decided prefix skips the remaining operands' evaluation.
  Value eval_binary_chain(const Expr& top) {
    const std::vector<Expr*> spine = left_spine(const_cast<Expr&>(top));
    Value a = eval(*spine.back()->args[0]);
    for (auto it = spine.rbegin(); it != spine.rend(); ++it) {
      const Expr& e = **it;
      if (e.op == Tok::AndAnd || e.op == Tok::OrOr) {
        const bool t = truth(a);
        a = (e.op == Tok::AndAnd ? !t : t) ? t : truth(*e.args[1]);
      } else {
        a = binary(e.op, a, e.args[0]->type, eval(*e.args[1]), e.args[1]->type, e.type, e.loc);
      }
    }
    return a;
  }

  // Strings name files and label output; one this long is a runaway loop, stopped before
  // its doublings exhaust memory.
  static constexpr size_t kMostStringBytes = size_t(64) << 20;

  Value binary(Tok op, const Value& a, const Type& ta, const Value& b, const Type& tb, const Type& r, const Loc& loc) {
    const Kind ka = ta.kind, kb = tb.kind;
    if (r.kind == Kind::String) {
      const std::string tail = kb == Kind::String ? std::string()
                               : kb == Kind::Int  ? std::to_string(b.as_int())
                                                  : format_value(b, tb);
      const std::string& rest = kb == Kind::String ? b.as_string() : tail;
      if (a.as_string().size() + rest.size() > kMostStringBytes)
        fail(loc, "a string of " + std::to_string(a.as_string().size() + rest.size()) +
                      " characters is longer than strings may be (" + format_bytes(double(kMostStringBytes)) + ")");
      return a.as_string() + rest;
    }
    if (r.kind == Kind::Bool) {
      if (ka == Kind::Bool || ka == Kind::String || ka == Kind::Vector) {
        const bool eq = ka == Kind::Bool     ? a.as_bool() == b.as_bool()
                        : ka == Kind::String ? a.as_string() == b.as_string()
                                             : a.as_vector() == b.as_vector();
        return op == Tok::Eq ? eq : !eq;
      }
      // Ints compare exactly (no rounding through double), mixed pairs as doubles.
      if (ka == Kind::Int && kb == Kind::Int) return compare(op, a.as_int(), b.as_int());
      return compare(op, a.as_float(), b.as_float());
    }
    if (r.kind == Kind::Int) {
      const int64_t x = a.as_int(), y = b.as_int();
      switch (op) {
        case Tok::Plus: return int64_t(uint64_t(x) + uint64_t(y));
        case Tok::Minus: return int64_t(uint64_t(x) - uint64_t(y));
        case Tok::Star: return int64_t(uint64_t(x) * uint64_t(y));
        case Tok::Slash:
          if (y == 0) fail(loc, "integer division by zero");
          if (y == -1) return int64_t(0 - uint64_t(x));
          return x / y;
        case Tok::Percent:
          if (y == 0) fail(loc, "integer remainder by zero");
          if (y == -1) return int64_t(0);
          return x % y;
        default: break;
      }
    }
    if (is_field(r.kind) || (r.kind == Kind::Float && (is_field(ka) || is_field(kb)))) {
      const Field x = to_field(a), y = to_field(b);
      switch (op) {
        case Tok::Plus: return x + y;
        case Tok::Minus: return x - y;
        case Tok::Star: return x * y;
        case Tok::Slash: return x / y;
        case Tok::Caret: return pow(x, y);
        default: break;
      }
    }
    // Plain floats, vectors and matrices: the same float32 operations, in the same order,
    // as constant folding and the tape (field/scalar_ops.h, math/vec3.h, math/mat3.h).
    if (is_scalar_like(ka) && is_scalar_like(kb)) {
      const float x = a.as_float(), y = b.as_float();
      switch (op) {
        case Tok::Plus: return scalar_ops::add(x, y);
        case Tok::Minus: return scalar_ops::sub(x, y);
        case Tok::Star: return scalar_ops::mul(x, y);
        case Tok::Slash: return scalar_ops::div(x, y);
        case Tok::Caret: return scalar_ops::pow(x, y);
        default: break;
      }
    }
    if (ka == Kind::Vector && kb == Kind::Vector) {
      switch (op) {
        case Tok::Plus: return a.as_vector() + b.as_vector();
        case Tok::Minus: return a.as_vector() - b.as_vector();
        case Tok::Star: return dot(a.as_vector(), b.as_vector());
        default: break;
      }
    }
    if (is_scalar_like(ka) && kb == Kind::Vector) return a.as_float() * b.as_vector();
    if (ka == Kind::Vector && is_scalar_like(kb))
      return op == Tok::Star ? a.as_vector() * b.as_float() : a.as_vector() / b.as_float();
    if (is_scalar_like(ka) && kb == Kind::Matrix) return a.as_float() * b.as_matrix();
    if (ka == Kind::Matrix && is_scalar_like(kb))
      return op == Tok::Star ? b.as_float() * a.as_matrix() : a.as_matrix() / b.as_float();
    if (ka == Kind::Matrix && kb == Kind::Vector) return a.as_matrix() * b.as_vector();
    if (ka == Kind::Vector && kb == Kind::Matrix) return a.as_vector() * b.as_matrix();
    if (ka == Kind::Matrix && kb == Kind::Matrix) {
      switch (op) {
        case Tok::Plus: return a.as_matrix() + b.as_matrix();
        case Tok::Minus: return a.as_matrix() - b.as_matrix();
        default: return a.as_matrix() * b.as_matrix();
      }
    }
    fail(loc, "internal: unhandled operator");
  }

  Value assign(const Expr& e) {
    const Expr& target = *e.args[0];
    Value value = eval(*e.args[1]);
    Type vt = e.args[1]->type;
    if (target.k == Expr::K::Index) {
      Value& arr_v = slot(target.args[0]->var);
      const int64_t i = eval(*target.args[1]).as_int();
      if (i < 0) fail(target.loc, "negative array index " + std::to_string(i));
      auto& arr = std::get<std::shared_ptr<Array>>(arr_v.v);
      // Arrays are shared by assignment: detach from other holders before writing, a copy
      // the memory limit counts as it counts growth.
      const bool shared = arr.use_count() > 1;
      try {
        const double elements = std::max(double(i + 1), shared ? double(arr->size()) : 0.0);
        check_allocation(elements * double(arr->element_bytes()),
                         "an array of " + std::to_string(int64_t(elements)) + " elements");
      } catch (const Error& err) { fail(target.loc, err.what()); }
      if (shared) arr = std::make_shared<Array>(*arr);
      const Type et = target.type;
      if (size_t(i) >= arr->size()) arr->resize(size_t(i) + 1, default_value(et));
      if (e.op != Tok::Assign) {
        const Type r = binary_result(compound(e.op), et, vt);
        value = binary(compound(e.op), (*arr)[size_t(i)], et, value, vt, r, e.loc);
        vt = r;
      }
      value = convert(value, vt, et);
      arr->set(size_t(i), value);
      return value;
    }
    Value& v = slot(target.var);
    if (e.op != Tok::Assign) {
      const Type r = binary_result(compound(e.op), target.type, vt);
      value = binary(compound(e.op), v, target.type, value, vt, r, e.loc);
      vt = r;
    }
    v = convert(value, vt, target.type);
    return v;
  }

  template <class T>
  static bool compare(Tok op, T x, T y) {
    switch (op) {
      case Tok::Lt: return x < y;
      case Tok::Le: return x <= y;
      case Tok::Gt: return x > y;
      case Tok::Ge: return x >= y;
      case Tok::Eq: return x == y;
      default: return x != y;
    }
  }

  static Tok compound(Tok t) {
    switch (t) {
      case Tok::PlusAssign: return Tok::Plus;
      case Tok::MinusAssign: return Tok::Minus;
      case Tok::StarAssign: return Tok::Star;
      default: return Tok::Slash;
    }
  }

  Value call(const Expr& e) {
    if (e.func) return call_user(*e.func, e);
    std::vector<Type> types;
    for (const auto& a : e.args) types.push_back(a->type);
    for (const auto& n : e.named) types.push_back(n.value->type);
    return call_builtin(e.text, *e.overload, e.args, e.named, e.arg_order, types, e.loc);
  }

  Value call_builtin(const std::string& name, const Overload& o, const std::vector<ExprPtr>& args,
                     const std::vector<NamedArg>& named, std::vector<int> order, const std::vector<Type>& types,
                     const Loc& loc) {
    std::vector<Value> raw;
    for (const auto& a : args) raw.push_back(eval(*a));
    for (const auto& n : named) raw.push_back(eval(*n.value));
    if (o.variadic) {  // print
      *opt_.out << print_line(raw, types) << '\n';
      opt_.out->flush();
      return {};
    }
    if (order.empty())
      for (size_t i = 0; i < o.params.size(); ++i) order.push_back(i < raw.size() ? int(i) : -1);
    CallArgs ca;
    ca.params = &o.params;
    ca.out = opt_.out;
    ca.err = opt_.err;
    ca.render = &opt_.render;
    ca.values = bind_arguments(o, order, raw, types);
    // Whatever a builtin (or a library under it) throws becomes an error at the call.
    try {
      return o.impl(ca);
    } catch (const Error& err) { fail(loc, err.what()); } catch (const std::bad_alloc&) {
      fail(loc, name + ": out of memory (FELT_MEMORY_LIMIT bounds what FELT allocates; coarser domains need less)");
    } catch (const std::exception& err) { fail(loc, name + ": " + err.what()); }
  }

  Value call_user(const FuncDecl& f, const Expr& e) {
    if (depth_ >= opt_.max_call_depth)
      fail(e.loc, "recursion is too deep: more than " + std::to_string(opt_.max_call_depth) + " nested calls (in '" +
                      f.name + "')");
    std::vector<Value> frame(size_t(f.frame_size));
    for (size_t i = 0; i < f.params.size(); ++i)
      frame[size_t(f.params[i].var.slot)] = convert(eval(*e.args[i]), e.args[i]->type, f.params[i].type);
    std::vector<Value>* saved = frame_;
    frame_ = &frame;
    ++depth_;
    const Flow flow = exec_body(f.body);
    --depth_;
    frame_ = saved;
    if (f.result.kind == Kind::Void) return {};
    if (flow != Flow::Return) fail(f.loc, "function '" + f.name + "' ended without returning a " + type_name(f.result));
    return convert(return_value_, return_type_, f.result);
  }

  const Script& prog_;
  const RunOptions& opt_;
  std::vector<Value> globals_;
  std::vector<Value>* frame_ = nullptr;
  Value return_value_;
  Type return_type_;
  int depth_ = 0;
  uint64_t steps_ = 0;
};

}  // namespace

void interpret(const Script& prog, const RunOptions& options) {
  // Deep script recursion nests C++ calls; give it room (the depth limit stops it first).
  run_with_stack(size_t(options.max_call_depth) * 64 * 1024 + (64u << 20), [&] { Interpreter(prog, options).run(); });
}

}  // namespace felt::lang
