// The lowering pass: derivative-free field graphs -> scalar SSA, with constant folding,
// algebraic simplification and value numbering as instructions are emitted.
#include "field/lower.h"

#include <array>
#include <map>
#include <unordered_map>

#include "field/leaf.h"
#include "util/error.h"
#include "util/memory_limit.h"

namespace felt {

namespace {

using Vals = std::array<SsaValue, 9>;
using T = FieldType;

// Hessian slot of entry (i, j) in the packed noise output (after value and gradient).
constexpr int kHessianSlot[3][3] = {{4, 5, 6}, {5, 7, 8}, {6, 8, 9}};

class Lowerer {
 public:
  explicit Lowerer(std::vector<LeafRef>& leaves) : leaves_(leaves) {
    root_ctx_ = context({b_.input(0), b_.input(1), b_.input(2)});
  }

  Vals lower_root(const NodeRef& n) { return lower(n, root_ctx_); }
  SsaBuilder& builder() { return b_; }

 private:
  using Pos = std::array<SsaValue, 3>;

  // The graph is a DAG but lowering instantiates each node once per position it is
  // read at, so nested compose() can make the program exponentially larger than the
  // graph: a budget turns that into an error instead of exhausted memory.
  static size_t kMostWork() { return size_t(memory_limit_bytes() / 512); }
  size_t work_ = 0;

  int context(const Pos& p) {
    auto [it, inserted] = ctx_ids_.emplace(p, int(ctx_pos_.size()));
    if (inserted) ctx_pos_.push_back(p);
    return it->second;
  }

  Vals lower(const NodeRef& n, int ctx) {
    // Values that do not depend on position are shared by every context.
    const int key_ctx = n->depends_on_position() ? ctx : -1;
    const auto key = std::make_pair(n.get(), key_ctx);
    auto it = memo_.find(key);
    if (it != memo_.end()) return it->second;
    if (++work_ > kMostWork()) {
      throw Error("the field is too large to compile: it lowers to more than " + std::to_string(kMostWork()) +
                  " operations (1 per 512 bytes of the memory limit). compose() of a field with itself in a "
                  "loop doubles it each time; cache an intermediate result with cachewrite");
    }
    const Vals v = lower_uncached(*n, ctx);
    memo_.emplace(key, v);
    return v;
  }

  SsaValue op(TapeOp o, SsaValue a, SsaValue b = 0, SsaValue c = 0) { return b_.op(o, a, b, c); }

  SsaValue dot3(SsaValue a0, SsaValue a1, SsaValue a2, SsaValue b0, SsaValue b1, SsaValue b2) {
    return op(TapeOp::Add, op(TapeOp::Add, op(TapeOp::Mul, a0, b0), op(TapeOp::Mul, a1, b1)), op(TapeOp::Mul, a2, b2));
  }

  uint32_t leaf_index(const std::shared_ptr<const Leaf>& leaf) {
    auto [it, inserted] = leaf_ids_.emplace(leaf.get(), uint32_t(leaves_.size()));
    if (inserted) leaves_.push_back(leaf);
    return it->second;
  }

  Vals lower_uncached(const Node& n, int ctx) {
    Vals r{};
    const int nc = component_count(n.type());
    auto kid = [&](size_t i) { return lower(n.child(i), ctx); };
    switch (n.op()) {
      case FieldOp::Constant:
        for (int i = 0; i < nc; ++i) r[size_t(i)] = b_.constant(n.payload().values[size_t(i)]);
        return r;
      case FieldOp::Identity: {
        const Pos p = ctx_pos_[size_t(ctx)];
        return {p[0], p[1], p[2]};
      }
      case FieldOp::Leaf: {
        // One instruction per (leaf, position), raised in place to the highest order
        // asked for, so a value and its gradient share one evaluation.
        const Leaf& leaf = *n.payload().leaf;
        const int order = n.payload().index, comps = leaf.components();
        const Pos p = ctx_pos_[size_t(ctx)];
        const uint32_t ins =
            b_.multi(TapeOp::Leaf, p.data(), leaf_index(n.payload().leaf), order, leaf_output_count(comps, order));
        for (int i = 0; i < nc; ++i) {
          const int slot = order == 0 ? i : (order == 1 ? comps + i : kHessianSlot[i / 3][i % 3]);
          r[size_t(i)] = make_value(ins, uint32_t(slot));
        }
        return r;
      }
      case FieldOp::Add:
      case FieldOp::Sub: {
        const Vals a = kid(0), b = kid(1);
        const TapeOp o = n.op() == FieldOp::Add ? TapeOp::Add : TapeOp::Sub;
        for (int i = 0; i < nc; ++i) r[size_t(i)] = op(o, a[size_t(i)], b[size_t(i)]);
        return r;
      }
      case FieldOp::Neg: {
        const Vals a = kid(0);
        for (int i = 0; i < nc; ++i) r[size_t(i)] = op(TapeOp::Neg, a[size_t(i)]);
        return r;
      }
      case FieldOp::Select: {
        const Vals c = kid(0), a = kid(1), b = kid(2);
        for (int i = 0; i < nc; ++i) r[size_t(i)] = op(TapeOp::Select, c[0], a[size_t(i)], b[size_t(i)]);
        return r;
      }
      case FieldOp::Scale: {
        const Vals s = kid(0), a = kid(1);
        for (int i = 0; i < nc; ++i) r[size_t(i)] = op(TapeOp::Mul, s[0], a[size_t(i)]);
        return r;
      }
      case FieldOp::Divide: {
        const Vals a = kid(0), s = kid(1);
        for (int i = 0; i < nc; ++i) r[size_t(i)] = op(TapeOp::Div, a[size_t(i)], s[0]);
        return r;
      }
      case FieldOp::Dot: {
        const Vals a = kid(0), b = kid(1);
        r[0] = dot3(a[0], a[1], a[2], b[0], b[1], b[2]);
        return r;
      }
      case FieldOp::MatVec: {
        const Vals m = kid(0), v = kid(1);
        for (int i = 0; i < 3; ++i)
          r[size_t(i)] = dot3(m[size_t(3 * i)], m[size_t(3 * i + 1)], m[size_t(3 * i + 2)], v[0], v[1], v[2]);
        return r;
      }
      case FieldOp::VecMat: {
        const Vals v = kid(0), m = kid(1);
        for (int j = 0; j < 3; ++j)
          r[size_t(j)] = dot3(v[0], v[1], v[2], m[size_t(j)], m[size_t(3 + j)], m[size_t(6 + j)]);
        return r;
      }
      case FieldOp::MatMul: {
        const Vals a = kid(0), b = kid(1);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            r[size_t(3 * i + j)] = dot3(a[size_t(3 * i)], a[size_t(3 * i + 1)], a[size_t(3 * i + 2)], b[size_t(j)],
                                        b[size_t(3 + j)], b[size_t(6 + j)]);
        return r;
      }
      case FieldOp::Abs: r[0] = op(TapeOp::Abs, kid(0)[0]); return r;
      case FieldOp::Sqrt: r[0] = op(TapeOp::Sqrt, kid(0)[0]); return r;
      case FieldOp::Exp: r[0] = op(TapeOp::Exp, kid(0)[0]); return r;
      case FieldOp::Log: r[0] = op(TapeOp::Log, kid(0)[0]); return r;
      case FieldOp::Sin: r[0] = op(TapeOp::Sin, kid(0)[0]); return r;
      case FieldOp::Acos: r[0] = op(TapeOp::Acos, kid(0)[0]); return r;
      case FieldOp::Asin: r[0] = op(TapeOp::Asin, kid(0)[0]); return r;
      case FieldOp::Tan: r[0] = op(TapeOp::Tan, kid(0)[0]); return r;
      case FieldOp::Floor: r[0] = op(TapeOp::Floor, kid(0)[0]); return r;
      case FieldOp::Atan2: r[0] = op(TapeOp::Atan2, kid(0)[0], kid(1)[0]); return r;
      case FieldOp::Mod: r[0] = op(TapeOp::Mod, kid(0)[0], kid(1)[0]); return r;
      case FieldOp::Cos: r[0] = op(TapeOp::Cos, kid(0)[0]); return r;
      case FieldOp::Sign: r[0] = op(TapeOp::Sign, kid(0)[0]); return r;
      case FieldOp::Mask: r[0] = op(TapeOp::Mask, kid(0)[0]); return r;
      case FieldOp::Pow: r[0] = op(TapeOp::Pow, kid(0)[0], kid(1)[0]); return r;
      case FieldOp::Min: r[0] = op(TapeOp::Min, kid(0)[0], kid(1)[0]); return r;
      case FieldOp::Max: r[0] = op(TapeOp::Max, kid(0)[0], kid(1)[0]); return r;
      case FieldOp::Component: r[0] = kid(0)[size_t(n.payload().index)]; return r;
      case FieldOp::MakeVector: {
        for (size_t i = 0; i < 3; ++i) r[i] = kid(i)[0];
        return r;
      }
      case FieldOp::MakeMatrix: {
        for (size_t i = 0; i < 3; ++i) {
          const Vals row = kid(i);
          for (size_t j = 0; j < 3; ++j) r[3 * i + j] = row[j];
        }
        return r;
      }
      case FieldOp::Compose: {
        const Vals x = kid(1);
        return lower(n.child(0), context({x[0], x[1], x[2]}));
      }
      case FieldOp::Partial: break;  // removed by expand_derivatives
    }
    FELT_ASSERT(false);
  }

  std::vector<LeafRef>& leaves_;
  std::unordered_map<const Leaf*, uint32_t> leaf_ids_;
  SsaBuilder b_;
  int root_ctx_ = 0;
  std::map<Pos, int> ctx_ids_;
  std::vector<Pos> ctx_pos_;
  struct PairHash {
    size_t operator()(const std::pair<const Node*, int>& k) const {
      return std::hash<const void*>()(k.first) * 31 + size_t(k.second);
    }
  };
  std::unordered_map<std::pair<const Node*, int>, Vals, PairHash> memo_;
};

}  // namespace

SsaProgram lower_to_ssa(const std::vector<Field>& roots, std::vector<LeafRef>& leaves) {
  Lowerer lowerer(leaves);
  SsaProgram out;
  for (const Field& r : roots) {
    const auto v = lowerer.lower_root(r.node());
    for (int i = 0; i < component_count(r.type()); ++i) out.results.push_back(v[size_t(i)]);
  }
  out.code = lowerer.builder().code();
  return out;
}

}  // namespace felt
