// The field algebra: type checking, and the structural simplifications that keep
// graphs small (constant folding, x+0, 1*x, compose of constants, ...).
#include "field/field.h"

#include <cmath>

#include "field/leaf.h"
#include "field/scalar_ops.h"
#include "util/error.h"

namespace felt {

namespace {

using T = FieldType;

NodeRef make(FieldOp op, FieldType type, std::vector<NodeRef> children, Payload p = {}) {
  return Node::make(op, type, std::move(children), std::move(p));
}

Field constant_of(FieldType t, const std::array<float, 9>& values) {
  Payload p;
  for (int i = 0; i < component_count(t); ++i) p.values[size_t(i)] = values[size_t(i)];
  return Field(make(FieldOp::Constant, t, {}, std::move(p)));
}

const std::array<float, 9>& values(const Field& f) { return f.node()->payload().values; }

bool is_zero(const Field& f) { return f.node()->is_constant_value(0.0f); }
bool is_one(const Field& f) { return f.type() == T::Scalar && f.node()->is_constant_value(1.0f); }
bool both_constant(const Field& a, const Field& b) { return a.node()->is_constant() && b.node()->is_constant(); }

[[noreturn]] void type_error(const char* what, const Field& a, const Field& b) {
  throw Error(std::string("cannot ") + what + " " + field_type_name(a.type()) + " and " + field_type_name(b.type()));
}

void require(const Field& f, FieldType t, const char* fn) {
  if (!f.valid()) throw Error(std::string(fn) + ": undefined field");
  if (f.type() != t)
    throw Error(std::string(fn) + " needs a " + field_type_name(t) + ", got a " + field_type_name(f.type()));
}

void require_valid(const Field& f, const char* fn) {
  if (!f.valid()) throw Error(std::string(fn) + ": undefined field");
}

template <class F>
Field fold_elementwise(const Field& a, const Field& b, F f) {
  std::array<float, 9> v{};
  for (int i = 0; i < component_count(a.type()); ++i) v[size_t(i)] = f(values(a)[size_t(i)], values(b)[size_t(i)]);
  return constant_of(a.type(), v);
}

Field unary_scalar(FieldOp op, const Field& a, const char* fn, float (*fold)(float)) {
  require(a, T::Scalar, fn);
  if (a.node()->is_constant()) return Field(fold(values(a)[0]));
  return Field(make(op, T::Scalar, {a.node()}));
}

Field scale(const Field& s, const Field& a) {
  if (is_zero(s) || is_zero(a)) return zero(a.type());
  if (is_one(s)) return a;
  if (s.node()->is_constant() && a.node()->is_constant()) {
    std::array<float, 9> v{};
    for (int i = 0; i < component_count(a.type()); ++i)
      v[size_t(i)] = scalar_ops::mul(values(s)[0], values(a)[size_t(i)]);
    return constant_of(a.type(), v);
  }
  if (a.type() == T::Scalar && a.node()->is_constant()) return scale(a, s);  // constant first
  return Field(make(FieldOp::Scale, a.type(), {s.node(), a.node()}));
}

}  // namespace

Field::Field(float value) : Field(constant(value)) {}
Field::Field(const Vec3& value) : Field(constant(value)) {}
Field::Field(const Mat3& value) : Field(constant(value)) {}

Field identity() { return Field(make(FieldOp::Identity, T::Vector, {})); }

Field leaf_field(std::shared_ptr<const Leaf> leaf, int order) {
  FELT_ASSERT(leaf != nullptr);
  const int c = leaf->components();
  FELT_ASSERT((c == 1 && order >= 0 && order <= 2) || (c == 3 && order >= 0 && order <= 1));
  constexpr T kScalarLeaf[3] = {T::Scalar, T::Vector, T::Matrix};
  const T t = c == 1 ? kScalarLeaf[order] : (order == 0 ? T::Vector : T::Matrix);
  Payload p;
  p.leaf = std::move(leaf);
  p.index = order;
  return Field(make(FieldOp::Leaf, t, {}, std::move(p)));
}

Field constant(float v) {
  std::array<float, 9> a{};
  a[0] = v;
  return constant_of(T::Scalar, a);
}
Field constant(const Vec3& v) { return constant_of(T::Vector, {v.x, v.y, v.z}); }
Field constant(const Mat3& m) {
  std::array<float, 9> a{};
  for (int i = 0; i < 9; ++i) a[size_t(i)] = m.m[i / 3][i % 3];
  return constant_of(T::Matrix, a);
}
Field zero(FieldType t) { return constant_of(t, {}); }

Field operator+(const Field& a, const Field& b) {
  require_valid(a, "+");
  require_valid(b, "+");
  if (a.type() != b.type()) type_error("add", a, b);
  if (is_zero(a)) return b;
  if (is_zero(b)) return a;
  if (both_constant(a, b)) return fold_elementwise(a, b, scalar_ops::add);
  return Field(make(FieldOp::Add, a.type(), {a.node(), b.node()}));
}

Field operator-(const Field& a, const Field& b) {
  require_valid(a, "-");
  require_valid(b, "-");
  if (a.type() != b.type()) type_error("subtract", a, b);
  if (is_zero(b)) return a;
  if (is_zero(a)) return -b;
  if (both_constant(a, b)) return fold_elementwise(a, b, scalar_ops::sub);
  if (a == b) return zero(a.type());
  return Field(make(FieldOp::Sub, a.type(), {a.node(), b.node()}));
}

Field operator-(const Field& a) {
  require_valid(a, "-");
  if (a.node()->op() == FieldOp::Neg) return Field(a.node()->child(0));
  if (a.node()->is_constant()) return fold_elementwise(a, a, [](float x, float) { return scalar_ops::neg(x); });
  return Field(make(FieldOp::Neg, a.type(), {a.node()}));
}

Field operator*(const Field& a, const Field& b) {
  require_valid(a, "*");
  require_valid(b, "*");
  const T ta = a.type(), tb = b.type();
  if (ta == T::Scalar) return scale(a, b);
  if (tb == T::Scalar) return scale(b, a);
  if (ta == T::Vector && tb == T::Vector) return dot(a, b);
  if (is_zero(a) || is_zero(b)) return zero(ta == T::Matrix && tb == T::Matrix ? T::Matrix : T::Vector);
  if (ta == T::Matrix && tb == T::Vector) return Field(make(FieldOp::MatVec, T::Vector, {a.node(), b.node()}));
  if (ta == T::Vector && tb == T::Matrix) return Field(make(FieldOp::VecMat, T::Vector, {a.node(), b.node()}));
  return Field(make(FieldOp::MatMul, T::Matrix, {a.node(), b.node()}));
}

Field operator/(const Field& a, const Field& b) {
  require_valid(a, "/");
  require_valid(b, "/");
  if (b.type() != T::Scalar) type_error("divide", a, b);
  if (is_one(b)) return a;
  // No 0/b = 0: b may be 0 where it is evaluated, and 0/0 is NaN (found by the
  // random-graph fuzzer: a quotient of derivatives folded to 0 where it is NaN).
  if (both_constant(a, b)) {
    std::array<float, 9> v{};
    for (int i = 0; i < component_count(a.type()); ++i)
      v[size_t(i)] = scalar_ops::div(values(a)[size_t(i)], values(b)[0]);
    return constant_of(a.type(), v);
  }
  return Field(make(FieldOp::Divide, a.type(), {a.node(), b.node()}));
}

Field pow(const Field& a, const Field& b) {
  require(a, T::Scalar, "pow");
  require(b, T::Scalar, "pow");
  if (is_one(b)) return a;
  if (both_constant(a, b)) return Field(scalar_ops::pow(values(a)[0], values(b)[0]));
  return Field(make(FieldOp::Pow, T::Scalar, {a.node(), b.node()}));
}

Field abs(const Field& a) { return unary_scalar(FieldOp::Abs, a, "abs", scalar_ops::abs); }
Field sqrt(const Field& a) { return unary_scalar(FieldOp::Sqrt, a, "sqrt", scalar_ops::sqrt); }
Field exp(const Field& a) { return unary_scalar(FieldOp::Exp, a, "exp", scalar_ops::exp); }
Field log(const Field& a) { return unary_scalar(FieldOp::Log, a, "log", scalar_ops::log); }
Field sin(const Field& a) { return unary_scalar(FieldOp::Sin, a, "sin", scalar_ops::sin); }
Field cos(const Field& a) { return unary_scalar(FieldOp::Cos, a, "cos", scalar_ops::cos); }
Field acos(const Field& a) { return unary_scalar(FieldOp::Acos, a, "acos", scalar_ops::acos); }
Field asin(const Field& a) { return unary_scalar(FieldOp::Asin, a, "asin", scalar_ops::asin); }
Field tan(const Field& a) { return unary_scalar(FieldOp::Tan, a, "tan", scalar_ops::tan); }
Field floor(const Field& a) { return unary_scalar(FieldOp::Floor, a, "floor", scalar_ops::floor); }

Field atan2(const Field& a, const Field& b) {
  require(a, T::Scalar, "atan2");
  require(b, T::Scalar, "atan2");
  if (both_constant(a, b)) return Field(scalar_ops::atan2(values(a)[0], values(b)[0]));
  return Field(make(FieldOp::Atan2, T::Scalar, {a.node(), b.node()}));
}

Field mod(const Field& a, const Field& b) {
  require(a, T::Scalar, "mod");
  require(b, T::Scalar, "mod");
  if (both_constant(a, b)) return Field(scalar_ops::mod(values(a)[0], values(b)[0]));
  return Field(make(FieldOp::Mod, T::Scalar, {a.node(), b.node()}));
}
Field sign(const Field& a) { return unary_scalar(FieldOp::Sign, a, "sign", scalar_ops::sign); }
Field mask(const Field& a) { return unary_scalar(FieldOp::Mask, a, "mask", scalar_ops::mask); }

Field min(const Field& a, const Field& b) {
  require(a, T::Scalar, "min");
  require(b, T::Scalar, "min");
  if (a == b) return a;
  if (both_constant(a, b)) return Field(scalar_ops::min(values(a)[0], values(b)[0]));
  return Field(make(FieldOp::Min, T::Scalar, {a.node(), b.node()}));
}

Field max(const Field& a, const Field& b) {
  require(a, T::Scalar, "max");
  require(b, T::Scalar, "max");
  if (a == b) return a;
  if (both_constant(a, b)) return Field(scalar_ops::max(values(a)[0], values(b)[0]));
  return Field(make(FieldOp::Max, T::Scalar, {a.node(), b.node()}));
}

Field clamp(const Field& a, const Field& lo, const Field& hi) { return min(max(a, lo), hi); }

Field select(const Field& c, const Field& a, const Field& b) {
  require(c, T::Scalar, "select");
  require_valid(a, "select");
  require_valid(b, "select");
  if (a.type() != b.type()) type_error("select between", a, b);
  if (a == b) return a;
  if (c.node()->is_constant()) return values(c)[0] >= 0 ? a : b;
  return Field(make(FieldOp::Select, a.type(), {c.node(), a.node(), b.node()}));
}

Field dot(const Field& a, const Field& b) {
  require(a, T::Vector, "dot");
  require(b, T::Vector, "dot");
  if (is_zero(a) || is_zero(b)) return zero(T::Scalar);
  if (both_constant(a, b)) {
    const auto &x = values(a), &y = values(b);
    return Field(dot(Vec3(x[0], x[1], x[2]), Vec3(y[0], y[1], y[2])));  // the tape's order
  }
  // Canonical operand order so a.b and b.a are one node.
  if (b.node().get() < a.node().get()) return Field(make(FieldOp::Dot, T::Scalar, {b.node(), a.node()}));
  return Field(make(FieldOp::Dot, T::Scalar, {a.node(), b.node()}));
}

Field component(const Field& v, int i) {
  require(v, T::Vector, "component");
  if (i < 0 || i > 2) throw Error("vector component index must be 0, 1 or 2");
  const Node& n = *v.node();
  if (n.is_constant()) return Field(n.payload().values[size_t(i)]);
  if (n.op() == FieldOp::MakeVector) return Field(n.child(size_t(i)));
  Payload p;
  p.index = i;
  return Field(make(FieldOp::Component, T::Scalar, {v.node()}, std::move(p)));
}

Field component(const Field& m, int i, int j) {
  require(m, T::Matrix, "component");
  if (i < 0 || i > 2 || j < 0 || j > 2) throw Error("matrix indices must be 0, 1 or 2");
  const Node& n = *m.node();
  if (n.is_constant()) return Field(n.payload().values[size_t(i * 3 + j)]);
  if (n.op() == FieldOp::MakeMatrix) return component(Field(n.child(size_t(i))), j);
  Payload p;
  p.index = i * 3 + j;
  return Field(make(FieldOp::Component, T::Scalar, {m.node()}, std::move(p)));
}

Field row(const Field& m, int i) {
  require(m, T::Matrix, "row");
  if (i < 0 || i > 2) throw Error("matrix row index must be 0, 1 or 2");
  if (m.node()->op() == FieldOp::MakeMatrix) return Field(m.node()->child(size_t(i)));
  return make_vector(component(m, i, 0), component(m, i, 1), component(m, i, 2));
}

Field make_vector(const Field& x, const Field& y, const Field& z) {
  require(x, T::Scalar, "vector");
  require(y, T::Scalar, "vector");
  require(z, T::Scalar, "vector");
  if (x.node()->is_constant() && y.node()->is_constant() && z.node()->is_constant())
    return constant(Vec3(values(x)[0], values(y)[0], values(z)[0]));
  // Reassembling the components of one vector gives that vector back.
  const Node &nx = *x.node(), &ny = *y.node(), &nz = *z.node();
  if (nx.op() == FieldOp::Component && ny.op() == FieldOp::Component && nz.op() == FieldOp::Component &&
      nx.child(0) == ny.child(0) && ny.child(0) == nz.child(0) && nx.child(0)->type() == T::Vector &&
      nx.payload().index == 0 && ny.payload().index == 1 && nz.payload().index == 2)
    return Field(nx.child(0));
  return Field(make(FieldOp::MakeVector, T::Vector, {x.node(), y.node(), z.node()}));
}

Field make_matrix(const Field& r0, const Field& r1, const Field& r2) {
  require(r0, T::Vector, "matrix");
  require(r1, T::Vector, "matrix");
  require(r2, T::Vector, "matrix");
  if (r0.node()->is_constant() && r1.node()->is_constant() && r2.node()->is_constant()) {
    std::array<float, 9> v{};
    for (int j = 0; j < 3; ++j) {
      v[size_t(j)] = values(r0)[size_t(j)];
      v[size_t(3 + j)] = values(r1)[size_t(j)];
      v[size_t(6 + j)] = values(r2)[size_t(j)];
    }
    return constant_of(T::Matrix, v);
  }
  return Field(make(FieldOp::MakeMatrix, T::Matrix, {r0.node(), r1.node(), r2.node()}));
}

Field cross(const Field& a, const Field& b) {
  require(a, T::Vector, "cross");
  require(b, T::Vector, "cross");
  const Field ax = component(a, 0), ay = component(a, 1), az = component(a, 2);
  const Field bx = component(b, 0), by = component(b, 1), bz = component(b, 2);
  return make_vector(ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx);
}

Field outer(const Field& a, const Field& b) {
  require(a, T::Vector, "outer");
  require(b, T::Vector, "outer");
  return make_matrix(component(a, 0) * b, component(a, 1) * b, component(a, 2) * b);
}

Field length(const Field& v) {
  require(v, T::Vector, "length");
  return sqrt(dot(v, v));
}

Field normalize(const Field& v) {
  require(v, T::Vector, "normalize");
  return v / length(v);
}

Field transpose(const Field& m) {
  require(m, T::Matrix, "transpose");
  auto col = [&](int j) { return make_vector(component(m, 0, j), component(m, 1, j), component(m, 2, j)); };
  return make_matrix(col(0), col(1), col(2));
}

Field trace(const Field& m) {
  require(m, T::Matrix, "trace");
  return component(m, 0, 0) + component(m, 1, 1) + component(m, 2, 2);
}

Field det(const Field& m) {
  require(m, T::Matrix, "det");
  auto e = [&](int i, int j) { return component(m, i, j); };
  return e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1)) - e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0)) +
         e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0));
}

Field inverse(const Field& m) {
  require(m, T::Matrix, "inverse");
  auto e = [&](int i, int j) { return component(m, i, j); };
  // Adjugate over determinant; the determinant reuses the adjugate's first column.
  const Field c00 = e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1);
  const Field c01 = e(0, 2) * e(2, 1) - e(0, 1) * e(2, 2);
  const Field c02 = e(0, 1) * e(1, 2) - e(0, 2) * e(1, 1);
  const Field c10 = e(1, 2) * e(2, 0) - e(1, 0) * e(2, 2);
  const Field c11 = e(0, 0) * e(2, 2) - e(0, 2) * e(2, 0);
  const Field c12 = e(0, 2) * e(1, 0) - e(0, 0) * e(1, 2);
  const Field c20 = e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0);
  const Field c21 = e(0, 1) * e(2, 0) - e(0, 0) * e(2, 1);
  const Field c22 = e(0, 0) * e(1, 1) - e(0, 1) * e(1, 0);
  const Field d = e(0, 0) * c00 + e(0, 1) * c10 + e(0, 2) * c20;
  return make_matrix(make_vector(c00, c01, c02), make_vector(c10, c11, c12), make_vector(c20, c21, c22)) / d;
}

Field compose(const Field& a, const Field& x) {
  require_valid(a, "compose");
  require(x, T::Vector, "compose");
  const Node& na = *a.node();
  if (!na.depends_on_position()) return a;
  if (x.node()->op() == FieldOp::Identity) return a;
  if (na.op() == FieldOp::Identity) return x;
  // Composition distributes over structure that does not look at position; pushing it
  // inward keeps leaves visible to the simplifier.
  if (na.op() == FieldOp::Component) {
    Payload p = na.payload();
    return Field(make(FieldOp::Component, T::Scalar, {compose(Field(na.child(0)), x).node()}, std::move(p)));
  }
  return Field(make(FieldOp::Compose, a.type(), {a.node(), x.node()}));
}

Field advect(const Field& a, const Field& u, const Field& dt) {
  require(u, T::Vector, "advect");
  require(dt, T::Scalar, "advect");
  return compose(a, identity() - dt * u);
}

Field partial(const Field& f, int axis) {
  require_valid(f, "partial");
  if (axis < 0 || axis > 2) throw Error("partial derivative axis must be 0, 1 or 2");
  if (!f.node()->depends_on_position()) return zero(f.type());
  if (f.node()->op() == FieldOp::Identity) {
    Vec3 e;
    e[axis] = 1;
    return constant(e);
  }
  Payload p;
  p.index = axis;
  return Field(make(FieldOp::Partial, f.type(), {f.node()}, std::move(p)));
}

Field grad(const Field& f) {
  require_valid(f, "grad");
  switch (f.type()) {
    case T::Scalar: return make_vector(partial(f, 0), partial(f, 1), partial(f, 2));
    case T::Vector: return make_matrix(partial(f, 0), partial(f, 1), partial(f, 2));
    case T::Matrix: break;
  }
  throw Error("grad of a matrixfield is not defined (it would be a 3-tensor)");
}

Field div(const Field& v) {
  require(v, T::Vector, "div");
  return component(partial(v, 0), 0) + component(partial(v, 1), 1) + component(partial(v, 2), 2);
}

Field curl(const Field& v) {
  require(v, T::Vector, "curl");
  auto d = [&](int j, int i) { return component(partial(v, i), j); };  // d v_j / d x_i
  return make_vector(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1));
}

}  // namespace felt
