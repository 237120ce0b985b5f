// The abstract syntax tree. Every node carries its source position; the checker fills
// in the annotations (types, resolved names and overloads) the interpreter runs on.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lang/token.h"
#include "lang/types.h"

namespace felt::lang {

struct Overload;
struct FuncDecl;
struct Expr;
struct Stmt;
using ExprPtr = std::unique_ptr<Expr>;
using StmtPtr = std::unique_ptr<Stmt>;

// Where a resolved variable lives: a global slot or a slot of the current call frame.
struct VarRef {
  bool global = false;
  int slot = -1;
};

struct NamedArg {
  std::string name;
  Loc loc;
  ExprPtr value;
};

struct Expr {
  enum class K { Int, Float, Bool, String, Name, Unary, Binary, Assign, IncDec, Call, Index, Tuple };
  K k;
  Loc loc;
  std::string text;  // Name, Call callee, String contents
  int64_t ival = 0;
  float fval = 0;
  bool bval = false;
  Tok op = Tok::End;          // Unary, Binary, Assign (= += ...), IncDec (++ --)
  bool prefix = false;        // IncDec
  std::vector<ExprPtr> args;  // operands, call arguments, tuple elements, [array, index]
  std::vector<NamedArg> named;

  // Annotations (checker)
  Type type;
  VarRef var;                          // Name
  const Overload* overload = nullptr;  // Call of a builtin
  const FuncDecl* func = nullptr;      // Call of a user function
  std::vector<int> arg_order;          // builtin call: for each parameter, the argument index or -1

  Expr(K kind, Loc l) : k(kind), loc(l) {}
  ~Expr();  // iterative: a 10^5-term chain must not recurse 10^5 destructors deep
  Expr(const Expr&) = delete;
  Expr& operator=(const Expr&) = delete;
};

// The binary nodes down the left operands of `top`, `top` first: a chain `a + b - c`
// parses left-deep, and passes walk this spine with a loop instead of recursing.
std::vector<Expr*> left_spine(Expr& top);

struct VarDecl {
  Type type;
  std::string name;
  Loc loc;
  Loc type_loc;
  ExprPtr init;              // `= expr`
  bool constructor = false;  // `name(args)`
  std::vector<ExprPtr> ctor_args;
  std::vector<NamedArg> ctor_named;
  std::vector<int> ctor_order;     // checker: parameter -> argument index
  bool param = false;              // `param type name = expr;`
  VarRef var;                      // checker
  const Overload* ctor = nullptr;  // checker: the constructor builtin
  bool used = false;
};

struct Stmt {
  enum class K { VarDecl, Expr, Block, If, For, While, Return, Break, Continue };
  K k;
  Loc loc;
  std::unique_ptr<VarDecl> decl;
  ExprPtr expr;                      // Expr, If/While condition, Return value, For condition
  StmtPtr init;                      // For
  ExprPtr step;                      // For
  std::vector<StmtPtr> body;         // Block statements
  StmtPtr then_branch, else_branch;  // If; loop body in then_branch
  // If: the `else if` arms between then_branch and else_branch, in order. A chain is
  // one statement, not a nest, so a long chain costs no depth.
  std::vector<std::pair<ExprPtr, StmtPtr>> else_ifs;
  Stmt(K kind, Loc l) : k(kind), loc(l) {}
};

struct FuncDecl {
  Type result;
  std::string name;
  Loc loc;
  std::vector<VarDecl> params;
  std::vector<StmtPtr> body;
  int frame_size = 0;  // checker: slots for params and locals
};

struct Script {
  std::vector<std::unique_ptr<SourceFile>> files;  // the main script and its includes
  std::vector<std::unique_ptr<FuncDecl>> funcs;
  std::vector<StmtPtr> statements;  // top level, in order
  int global_count = 0;             // checker
  // Variables a host program (the Python module) defines before the script runs, with
  // their types; RunOptions::host_values gives their values.
  std::vector<std::unique_ptr<VarDecl>> host_globals;
};

}  // namespace felt::lang
