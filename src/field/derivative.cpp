// Symbolic differentiation of field graphs, one partial derivative at a time.
#include "field/derivative.h"

#include <map>
#include <unordered_map>

#include "field/leaf.h"
#include "util/error.h"

namespace felt {

namespace {

using T = FieldType;

Vec3 unit(int axis) {
  Vec3 e;
  e[axis] = 1;
  return e;
}

// Rebuilds `n` over new children through the public builders, so the usual
// simplifications apply to rewritten graphs too.
Field rebuild(const Node& n, const std::vector<Field>& c) {
  switch (n.op()) {
    case FieldOp::Constant:
    case FieldOp::Identity:
    case FieldOp::Leaf: return Field(Node::make(n.op(), n.type(), {}, n.payload()));
    case FieldOp::Add: return c[0] + c[1];
    case FieldOp::Sub: return c[0] - c[1];
    case FieldOp::Neg: return -c[0];
    case FieldOp::Select: return select(c[0], c[1], c[2]);
    case FieldOp::Scale:
    case FieldOp::Dot:
    case FieldOp::MatVec:
    case FieldOp::VecMat:
    case FieldOp::MatMul: return c[0] * c[1];
    case FieldOp::Divide: return c[0] / c[1];
    case FieldOp::Abs: return abs(c[0]);
    case FieldOp::Sqrt: return sqrt(c[0]);
    case FieldOp::Exp: return exp(c[0]);
    case FieldOp::Log: return log(c[0]);
    case FieldOp::Sin: return sin(c[0]);
    case FieldOp::Acos: return acos(c[0]);
    case FieldOp::Asin: return asin(c[0]);
    case FieldOp::Tan: return tan(c[0]);
    case FieldOp::Floor: return floor(c[0]);
    case FieldOp::Atan2: return atan2(c[0], c[1]);
    case FieldOp::Mod: return mod(c[0], c[1]);
    case FieldOp::Cos: return cos(c[0]);
    case FieldOp::Sign: return sign(c[0]);
    case FieldOp::Mask: return mask(c[0]);
    case FieldOp::Pow: return pow(c[0], c[1]);
    case FieldOp::Min: return min(c[0], c[1]);
    case FieldOp::Max: return max(c[0], c[1]);
    case FieldOp::Component: {
      const int i = n.payload().index;
      return c[0].type() == T::Vector ? component(c[0], i) : component(c[0], i / 3, i % 3);
    }
    case FieldOp::MakeVector: return make_vector(c[0], c[1], c[2]);
    case FieldOp::MakeMatrix: return make_matrix(c[0], c[1], c[2]);
    case FieldOp::Compose: return compose(c[0], c[1]);
    case FieldOp::Partial: return partial(c[0], n.payload().index);
  }
  FELT_ASSERT(false);
}

class Differentiator {
 public:
  // The graph with every Partial replaced.
  Field expand(const NodeRef& n) {
    auto it = expanded_.find(n.get());
    if (it != expanded_.end()) return it->second;
    Field result;
    if (n->op() == FieldOp::Partial) {
      result = d(expand(n->child(0)).node(), n->payload().index);
    } else {
      std::vector<Field> kids;
      bool changed = false;
      for (const NodeRef& c : n->children()) {
        kids.push_back(expand(c));
        changed |= kids.back().node() != c;
      }
      result = changed ? rebuild(*n, kids) : Field(n);
    }
    keep_.push_back(n);
    expanded_.emplace(n.get(), result);
    return result;
  }

 private:
  // d f / d x_axis of a Partial-free graph.
  Field d(const NodeRef& n, int axis) {
    if (!n->depends_on_position()) return zero(n->type());
    const auto key = std::make_pair(n.get(), axis);
    auto it = derived_.find(key);
    if (it != derived_.end()) return it->second;
    Field result = derive(n, axis);
    keep_.push_back(n);
    derived_.emplace(key, result);
    return result;
  }

  Field kid(const NodeRef& n, size_t i) { return Field(n->child(i)); }
  Field dk(const NodeRef& n, size_t i, int axis) { return d(n->child(i), axis); }

  // Central difference of a field along a world axis.
  static Field central_difference(const Field& f, int axis, float h) {
    const Field offset = constant(unit(axis) * h);
    return (compose(f, identity() + offset) - compose(f, identity() - offset)) / Field(2 * h);
  }

  Field derive(const NodeRef& n, int axis) {
    const Field f(n);
    switch (n->op()) {
      case FieldOp::Constant: return zero(n->type());
      case FieldOp::Identity: return constant(unit(axis));
      case FieldOp::Leaf: {
        // The leaf's next derivative order where it has one (d/dx_i of a value is
        // component i of the gradient; of a gradient, row i of the Hessian or of the
        // vector leaf's Jacobian), else central differences of its highest.
        const Payload& p = n->payload();
        if (p.index >= p.leaf->max_order()) return central_difference(f, axis, p.leaf->difference_step());
        const Field higher = leaf_field(p.leaf, p.index + 1);
        return higher.type() == T::Vector ? component(higher, axis) : row(higher, axis);
      }
      case FieldOp::Add: return dk(n, 0, axis) + dk(n, 1, axis);
      case FieldOp::Sub: return dk(n, 0, axis) - dk(n, 1, axis);
      case FieldOp::Neg: return -dk(n, 0, axis);
      case FieldOp::Select: return select(kid(n, 0), dk(n, 1, axis), dk(n, 2, axis));
      case FieldOp::Scale:
      case FieldOp::Dot:
      case FieldOp::MatVec:
      case FieldOp::VecMat:
      case FieldOp::MatMul:  // product rule; `*` picks the right product for the types
        return dk(n, 0, axis) * kid(n, 1) + kid(n, 0) * dk(n, 1, axis);
      case FieldOp::Divide: {
        const Field a = kid(n, 0), s = kid(n, 1);
        return dk(n, 0, axis) / s - (dk(n, 1, axis) / (s * s)) * a;
      }
      case FieldOp::Abs: return sign(kid(n, 0)) * dk(n, 0, axis);
      // At sqrt(0) the slope is infinite or, where the argument is flat (|max(q, 0)| inside
      // a box), 0/0: take 0, so SDFs built from length() have finite gradients everywhere.
      // A NaN argument keeps its NaN (select takes its last operand on NaN).
      case FieldOp::Sqrt: return select(-f, zero(T::Scalar), dk(n, 0, axis) / (Field(2.0f) * f));
      case FieldOp::Exp: return f * dk(n, 0, axis);
      case FieldOp::Log: return dk(n, 0, axis) / kid(n, 0);
      case FieldOp::Sin: return cos(kid(n, 0)) * dk(n, 0, axis);
      case FieldOp::Cos: return -(sin(kid(n, 0)) * dk(n, 0, axis));
      // Infinite at +-1, as the slope is; NaN beyond, as the value is.
      case FieldOp::Acos: return -(dk(n, 0, axis) / sqrt(Field(1.0f) - kid(n, 0) * kid(n, 0)));
      case FieldOp::Asin: return dk(n, 0, axis) / sqrt(Field(1.0f) - kid(n, 0) * kid(n, 0));
      case FieldOp::Tan: return (Field(1.0f) + f * f) * dk(n, 0, axis);
      case FieldOp::Floor: return zero(T::Scalar);  // flat between its steps
      case FieldOp::Atan2: {                        // d atan2(a, b) = (b da - a db) / (a^2 + b^2); NaN at the origin
        const Field a = kid(n, 0), b = kid(n, 1);
        return (b * dk(n, 0, axis) - a * dk(n, 1, axis)) / (a * a + b * b);
      }
      case FieldOp::Mod:  // between its jumps: da - floor(a / b) db
        return dk(n, 0, axis) - floor(kid(n, 0) / kid(n, 1)) * dk(n, 1, axis);
      case FieldOp::Sign:
      case FieldOp::Mask: return zero(T::Scalar);
      case FieldOp::Pow: {
        const Field a = kid(n, 0), b = kid(n, 1);
        const Field da = dk(n, 0, axis), db = dk(n, 1, axis);
        Field d = b * pow(a, b - Field(1.0f)) * da;
        if (b.node()->depends_on_position()) d = d + f * log(a) * db;
        // At a = 0, b a^(b-1) is infinite for b < 1 (0 * inf where a is flat) and
        // a^b log(a) is 0 * -inf: take 0 there, as for sqrt. A constant b >= 1 needs no care.
        const Node& nb = *b.node();
        if (nb.is_constant() && nb.payload().values[0] >= 1.0f) return d;
        return select(-abs(a), zero(T::Scalar), d);
      }
      // The branch the value takes: min is b < a ? b : a, so a NaN b keeps a and da (select
      // takes its last operand on NaN). At a tie either one-sided derivative is right.
      case FieldOp::Min: return select(kid(n, 0) - kid(n, 1), dk(n, 1, axis), dk(n, 0, axis));
      case FieldOp::Max: return select(kid(n, 1) - kid(n, 0), dk(n, 1, axis), dk(n, 0, axis));
      case FieldOp::Component: {
        const int i = n->payload().index;
        const Field dv = dk(n, 0, axis);
        return dv.type() == T::Vector ? component(dv, i) : component(dv, i / 3, i % 3);
      }
      case FieldOp::MakeVector: return make_vector(dk(n, 0, axis), dk(n, 1, axis), dk(n, 2, axis));
      case FieldOp::MakeMatrix: return make_matrix(dk(n, 0, axis), dk(n, 1, axis), dk(n, 2, axis));
      case FieldOp::Compose: {
        // d/dx_i A(X(x)) = sum_k (d X_k / d x_i) (d_k A)(X(x))
        const Field x = kid(n, 1);
        const Field dx = dk(n, 1, axis);
        Field sum = zero(n->type());
        for (int k = 0; k < 3; ++k) {
          const Field w = component(dx, k);
          if (w.node()->is_constant_value(0.0f)) continue;
          sum = sum + w * compose(dk(n, 0, k), x);
        }
        return sum;
      }
      case FieldOp::Partial: break;
    }
    FELT_ASSERT(false);
  }

  std::unordered_map<const Node*, Field> expanded_;
  std::map<std::pair<const Node*, int>, Field> derived_;
  std::vector<NodeRef> keep_;  // keeps memo keys alive so their addresses stay unique
};

}  // namespace

std::vector<Field> expand_derivatives(const std::vector<Field>& roots) {
  Differentiator diff;
  std::vector<Field> out;
  out.reserve(roots.size());
  for (const Field& r : roots) out.push_back(diff.expand(r.node()));
  return out;
}

}  // namespace felt
