// Field: a typed handle on an immutable expression graph, and the algebra that builds
// graphs. Every builder is O(1): it creates (or finds) one node and evaluates nothing.
#pragma once

#include <memory>
#include <string>

#include "field/node.h"
#include "math/mat3.h"

namespace felt {

class Field {
 public:
  Field() = default;
  explicit Field(NodeRef node) : node_(std::move(node)) {}
  Field(float value);        // NOLINT: numbers promote to constant scalar fields
  Field(const Vec3& value);  // NOLINT: as do vectors
  Field(const Mat3& value);  // NOLINT: and matrices

  bool valid() const { return node_ != nullptr; }
  FieldType type() const { return node_->type(); }
  const NodeRef& node() const { return node_; }
  bool operator==(const Field& o) const { return node_ == o.node_; }

 private:
  NodeRef node_;
};

// Leaves
Field identity();  // the position x
// A leaf's value (order 0), or its gradient (1) or Hessian (2): a scalar leaf gives a
// scalar, vector and matrix field by order, a vector leaf a vector and (order 1) matrix.
Field leaf_field(std::shared_ptr<const Leaf> leaf, int order = 0);
Field constant(float v);
Field constant(const Vec3& v);
Field constant(const Mat3& m);
Field zero(FieldType t);

// Arithmetic. `*` follows the notes: scalar*any scales, vector*vector is the inner
// product, matrix*vector, vector*matrix and matrix*matrix are the linear-algebra
// products. Type mismatches throw felt::Error naming both types.
Field operator+(const Field& a, const Field& b);
Field operator-(const Field& a, const Field& b);
Field operator-(const Field& a);
Field operator*(const Field& a, const Field& b);
Field operator/(const Field& a, const Field& b);
Field pow(const Field& a, const Field& b);

// Scalar functions (scalar fields only)
Field abs(const Field& a);
Field sqrt(const Field& a);
Field acos(const Field& a);
Field asin(const Field& a);
Field tan(const Field& a);
Field floor(const Field& a);
Field atan2(const Field& a, const Field& b);  // the angle of the point (b, a)
Field mod(const Field& a, const Field& b);    // a - b floor(a / b)
Field exp(const Field& a);
Field log(const Field& a);
Field sin(const Field& a);
Field cos(const Field& a);
Field sign(const Field& a);
Field mask(const Field& a);  // 1 where a >= 0 (eq. 5.3)
Field min(const Field& a, const Field& b);
Field max(const Field& a, const Field& b);
Field clamp(const Field& a, const Field& lo, const Field& hi);
// c >= 0 ? a : b, per point; c scalar, a and b of one type.
Field select(const Field& c, const Field& a, const Field& b);

// Vectors and matrices
Field dot(const Field& a, const Field& b);
Field cross(const Field& a, const Field& b);
Field outer(const Field& a, const Field& b);  // outer(a,b)[i][j] = a_i b_j
Field length(const Field& v);
Field normalize(const Field& v);
Field transpose(const Field& m);
Field trace(const Field& m);
Field det(const Field& m);
Field inverse(const Field& m);
Field component(const Field& v, int i);         // vector component
Field component(const Field& m, int i, int j);  // matrix entry, row i column j
Field row(const Field& m, int i);
Field make_vector(const Field& x, const Field& y, const Field& z);
Field make_matrix(const Field& row0, const Field& row1, const Field& row2);

// Space
// compose(A, X)(x) = A(X(x)) for A of any type and X a vector field.
Field compose(const Field& a, const Field& x);
// advect(A, u, dt) = compose(A, identity() - dt * u): one semi-Lagrangian step (eq. 6.4).
Field advect(const Field& a, const Field& u, const Field& dt);

// Derivatives, exact for procedural graphs (chain rule through compose), the
// interpolant's derivative for caches. grad(s)[i] = ds/dx_i; grad(v)[i][j] = dv_j/dx_i,
// so grad(grad(s)) is the Hessian. grad of a matrix field throws felt::Error.
Field partial(const Field& f, int axis);  // same type as f
Field grad(const Field& f);
Field div(const Field& v);
Field curl(const Field& v);

}  // namespace felt
