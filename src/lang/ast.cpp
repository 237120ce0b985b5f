// The syntax tree's non-recursive helpers.
#include "lang/ast.h"

namespace felt::lang {

Expr::~Expr() {
  // Children are detached onto a worklist and destroyed one at a time, each with its own
  // children already moved out, so destruction depth is 1 whatever the tree's shape.
  std::vector<ExprPtr> pending;
  const auto detach = [&pending](Expr& e) {
    for (ExprPtr& a : e.args) pending.push_back(std::move(a));
    for (NamedArg& n : e.named) pending.push_back(std::move(n.value));
  };
  detach(*this);
  while (!pending.empty()) {
    ExprPtr e = std::move(pending.back());
    pending.pop_back();
    if (e) detach(*e);
  }
}

std::vector<Expr*> left_spine(Expr& top) {
  std::vector<Expr*> spine;
  for (Expr* e = &top; e->k == Expr::K::Binary; e = e->args[0].get()) spine.push_back(e);
  return spine;
}

}  // namespace felt::lang
