// Immutable, hash-consed nodes of field expression graphs.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "field/field_type.h"

namespace felt {

enum class FieldOp : unsigned char {
#define FELT_OP(name, arity, doc) name,
#include "field/ops.def"
#undef FELT_OP
};

const char* field_op_name(FieldOp op);
int field_op_arity(FieldOp op);

class Leaf;
class Node;
using NodeRef = std::shared_ptr<const Node>;

// Everything that distinguishes two leaves (or parameterised ops) besides children.
struct Payload {
  std::array<float, 9> values{};     // Constant
  int index = 0;                     // Component, Partial (axis), Leaf (derivative order)
  std::shared_ptr<const Leaf> leaf;  // Leaf
};

// A node is created only through Node::make, which returns the existing node when an
// equal one (same op, type, payload and children) is alive, so equal subexpressions are
// one node and pointer equality is structural equality.
class Node {
 public:
  static NodeRef make(FieldOp op, FieldType type, std::vector<NodeRef> children, Payload payload = {});

  FieldOp op() const { return op_; }
  FieldType type() const { return type_; }
  const std::vector<NodeRef>& children() const { return children_; }
  const NodeRef& child(size_t i) const { return children_[i]; }
  const Payload& payload() const { return payload_; }
  // False when the value is the same at every position (so composing it is a no-op).
  bool depends_on_position() const { return depends_on_position_; }
  size_t hash() const { return hash_; }
  // Longest path to a leaf; recursive passes use it to pick a large enough stack.
  uint32_t depth() const { return depth_; }

  bool is_constant() const { return op_ == FieldOp::Constant; }
  // A constant whose every component is exactly `v`.
  bool is_constant_value(float v) const;

  // Deep chains (1000s of advection steps) are destroyed iteratively, not recursively.
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // Number of nodes currently alive (for tests of memory growth).
  static size_t live_count();
  // Building a node beyond this many alive throws felt::Error: an exponentially growing
  // expression is stopped with a message instead of exhausting memory. 0 restores the
  // default (FELT_MAX_NODES, else one per 2 KiB of the memory limit).
  static size_t max_live_nodes();
  static void set_max_live_nodes(size_t n);

 private:
  Node(FieldOp op, FieldType type, std::vector<NodeRef> children, Payload payload, size_t hash);
  bool same_as(FieldOp op, FieldType type, const std::vector<NodeRef>& children, const Payload& payload) const;

  FieldOp op_;
  FieldType type_;
  bool depends_on_position_;
  uint32_t depth_ = 1;
  size_t hash_;
  std::vector<NodeRef> children_;
  Payload payload_;
};

}  // namespace felt
