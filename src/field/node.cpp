// Hash-consing of field nodes and their iterative destruction.
#include "field/node.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <unordered_map>

#include "field/leaf.h"
#include "util/error.h"
#include "util/memory_limit.h"

namespace felt {

const char* field_type_name(FieldType t) {
  switch (t) {
    case FieldType::Scalar: return "scalarfield";
    case FieldType::Vector: return "vectorfield";
    case FieldType::Matrix: return "matrixfield";
  }
  return "?";
}

const char* field_op_name(FieldOp op) {
  switch (op) {
#define FELT_OP(name, arity, doc) \
  case FieldOp::name:             \
    return #name;
#include "field/ops.def"
#undef FELT_OP
  }
  return "?";
}

int field_op_arity(FieldOp op) {
  switch (op) {
#define FELT_OP(name, arity, doc) \
  case FieldOp::name:             \
    return arity;
#include "field/ops.def"
#undef FELT_OP
  }
  return 0;
}

namespace {

std::atomic<size_t> g_live{0};

size_t hash_combine(size_t h, size_t v) { return h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2)); }

size_t hash_of(FieldOp op, FieldType type, const std::vector<NodeRef>& children, const Payload& p) {
  size_t h = hash_combine(size_t(op), size_t(type));
  for (const NodeRef& c : children) h = hash_combine(h, std::hash<const void*>()(c.get()));
  for (float v : p.values) {
    uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = hash_combine(h, bits);
  }
  h = hash_combine(h, size_t(p.index));
  if (p.leaf) h = hash_combine(h, p.leaf->hash());
  return h;
}

// The intern table holds weak references; expired entries are swept whenever the table
// has doubled since the last sweep, so its size stays proportional to live nodes.
class InternTable {
 public:
  template <class Same>
  NodeRef find(size_t hash, const Same& same) {
    auto [lo, hi] = table_.equal_range(hash);
    for (auto it = lo; it != hi; ++it) {
      NodeRef n = it->second.lock();
      if (n && same(*n)) return n;
    }
    return nullptr;
  }
  void insert(size_t hash, const NodeRef& n) {
    if (table_.size() >= sweep_at_) sweep();
    table_.emplace(hash, n);
  }
  std::mutex mutex;

 private:
  void sweep() {
    for (auto it = table_.begin(); it != table_.end();) it = it->second.expired() ? table_.erase(it) : std::next(it);
    sweep_at_ = std::max<size_t>(4096, 2 * table_.size());
  }
  std::unordered_multimap<size_t, std::weak_ptr<const Node>> table_;
  size_t sweep_at_ = 4096;
};

InternTable& intern_table() {
  static InternTable* table = new InternTable;  // never destroyed: nodes may outlive main
  return *table;
}

bool payload_equal(const Payload& a, const Payload& b) {
  return std::memcmp(a.values.data(), b.values.data(), sizeof a.values) == 0 && a.index == b.index &&
         (a.leaf == b.leaf || (a.leaf && b.leaf && a.leaf->same_as(*b.leaf)));
}

// Children of nodes being destroyed are parked here instead of being released inside
// the destructor, turning a recursive teardown of a deep chain into a loop.
thread_local std::vector<NodeRef>* t_pending_release = nullptr;

}  // namespace

Node::Node(FieldOp op, FieldType type, std::vector<NodeRef> children, Payload payload, size_t hash)
    : op_(op), type_(type), hash_(hash), children_(std::move(children)), payload_(std::move(payload)) {
  // Leaves other than constants depend on position; other nodes when a child does.
  depends_on_position_ = op_ == FieldOp::Identity || op_ == FieldOp::Leaf;
  for (const NodeRef& c : children_) depends_on_position_ |= c->depends_on_position();
  for (const NodeRef& c : children_) depth_ = std::max(depth_, c->depth() + 1);
  ++g_live;
}

Node::~Node() {
  --g_live;
  if (t_pending_release) {
    for (NodeRef& c : children_) t_pending_release->push_back(std::move(c));
    return;
  }
  std::vector<NodeRef> pending;
  t_pending_release = &pending;
  for (NodeRef& c : children_) pending.push_back(std::move(c));
  while (!pending.empty()) {
    NodeRef n = std::move(pending.back());
    pending.pop_back();
    n.reset();  // may append this node's children to `pending`
  }
  t_pending_release = nullptr;
}

size_t Node::live_count() { return g_live.load(); }

namespace {
std::atomic<size_t> g_max_live{0};
}

// Nodes and what the passes build from them take about 1-2 KiB each, so by default the
// graph may hold one node per 2 KiB of the memory limit.
size_t Node::max_live_nodes() {
  if (const size_t m = g_max_live.load()) return m;
  static const size_t from_env = [] {
    const char* env = std::getenv("FELT_MAX_NODES");
    const long long v = env ? std::atoll(env) : 0;
    return v > 0 ? size_t(v) : size_t(0);
  }();
  return from_env ? from_env : size_t(memory_limit_bytes() / 2048);
}

void Node::set_max_live_nodes(size_t n) { g_max_live.store(n); }

bool Node::same_as(FieldOp op, FieldType type, const std::vector<NodeRef>& children, const Payload& payload) const {
  return op_ == op && type_ == type && children_ == children && payload_equal(payload_, payload);
}

bool Node::is_constant_value(float v) const {
  if (op_ != FieldOp::Constant) return false;
  for (int i = 0; i < component_count(type_); ++i)
    if (payload_.values[size_t(i)] != v) return false;
  return true;
}

NodeRef Node::make(FieldOp op, FieldType type, std::vector<NodeRef> children, Payload payload) {
  FELT_ASSERT(int(children.size()) == field_op_arity(op));
  for (const NodeRef& c : children) FELT_ASSERT(c != nullptr);
  const size_t h = hash_of(op, type, children, payload);
  InternTable& table = intern_table();
  std::lock_guard<std::mutex> lock(table.mutex);
  NodeRef found = table.find(h, [&](const Node& n) { return n.same_as(op, type, children, payload); });
  if (found) return found;
  if (g_live.load() >= max_live_nodes()) {
    throw Error("field expressions hold " + std::to_string(g_live.load()) +
                " nodes, the most allowed (FELT_MAX_NODES, or 1 per 2 KiB of the memory limit): "
                "an expression that grows exponentially, such as a field composed with itself in a loop?");
  }
  NodeRef n(new Node(op, type, std::move(children), std::move(payload), h));
  table.insert(h, n);
  return n;
}

}  // namespace felt
