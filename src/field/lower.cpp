// Lowering: derivative-free field graphs -> scalar SSA -> register-allocated tape.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <unordered_map>

#include "field/derivative.h"
#include "field/tape.h"
#include "field/ssa.h"
#include "field/leaf.h"
#include "util/error.h"
#include "util/large_stack.h"

namespace felt {

const char* tape_op_name(TapeOp op) {
  switch (op) {
#define FELT_TAPE_OP(name, inputs, doc) \
  case TapeOp::name:                    \
    return #name;
#include "field/tape_ops.def"
#undef FELT_TAPE_OP
  }
  return "?";
}

int tape_op_inputs(TapeOp op) {
  switch (op) {
#define FELT_TAPE_OP(name, inputs, doc) \
  case TapeOp::name:                    \
    return inputs;
#include "field/tape_ops.def"
#undef FELT_TAPE_OP
  }
  return 0;
}

namespace {

using Vals = std::array<SsaValue, 9>;
using T = FieldType;

// Hessian slot of entry (i, j) in the packed noise output (after value and gradient).
constexpr int kHessianSlot[3][3] = {{4, 5, 6}, {5, 7, 8}, {6, 8, 9}};

class Lowerer {
 public:
  explicit Lowerer(Tape& program) : program_(program) {
    root_ctx_ = context({b_.input(0), b_.input(1), b_.input(2)});
  }

  Vals lower_root(const NodeRef& n) { return lower(n, root_ctx_); }
  SsaBuilder& builder() { return b_; }

 private:
  using Pos = std::array<SsaValue, 3>;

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
    const Vals v = lower_uncached(*n, ctx);
    memo_.emplace(key, v);
    return v;
  }

  SsaValue op(TapeOp o, SsaValue a, SsaValue b = 0, SsaValue c = 0) { return b_.op(o, a, b, c); }

  SsaValue dot3(SsaValue a0, SsaValue a1, SsaValue a2, SsaValue b0, SsaValue b1, SsaValue b2) {
    return op(TapeOp::Add, op(TapeOp::Add, op(TapeOp::Mul, a0, b0), op(TapeOp::Mul, a1, b1)),
              op(TapeOp::Mul, a2, b2));
  }

  uint32_t leaf_index(const std::shared_ptr<const Leaf>& leaf) {
    auto [it, inserted] = leaf_ids_.emplace(leaf.get(), uint32_t(program_.leaves.size()));
    if (inserted) program_.leaves.push_back(leaf);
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
        const uint32_t ins = b_.multi(TapeOp::Leaf, p.data(), leaf_index(n.payload().leaf), order,
                                      leaf_output_count(comps, order));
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
            r[size_t(3 * i + j)] = dot3(a[size_t(3 * i)], a[size_t(3 * i + 1)], a[size_t(3 * i + 2)],
                                        b[size_t(j)], b[size_t(3 + j)], b[size_t(6 + j)]);
        return r;
      }
      case FieldOp::Abs: r[0] = op(TapeOp::Abs, kid(0)[0]); return r;
      case FieldOp::Sqrt: r[0] = op(TapeOp::Sqrt, kid(0)[0]); return r;
      case FieldOp::Exp: r[0] = op(TapeOp::Exp, kid(0)[0]); return r;
      case FieldOp::Log: r[0] = op(TapeOp::Log, kid(0)[0]); return r;
      case FieldOp::Sin: r[0] = op(TapeOp::Sin, kid(0)[0]); return r;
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

  Tape& program_;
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

// Dead-code elimination and linear-scan register allocation. Outputs of an instruction
// get registers before its inputs are released, so an output never aliases an input
// (the evaluator's loops rely on that to vectorise).
void allocate(const std::vector<SsaInstr>& ssa, const std::vector<SsaValue>& results, Tape& prog) {
  const size_t n = ssa.size();
  std::vector<std::vector<uint32_t>> uses_left(n);
  std::vector<uint8_t> live(n, 0);
  std::vector<std::vector<uint8_t>> slot_live(n);
  for (size_t i = 0; i < n; ++i) {
    uses_left[i].assign(ssa[i].nout, 0);
    slot_live[i].assign(ssa[i].nout, 0);
  }
  constexpr uint32_t kForever = 1u << 30;
  for (SsaValue v : results) {
    live[value_instr(v)] = 1;
    slot_live[value_instr(v)][value_slot(v)] = 1;
    uses_left[value_instr(v)][value_slot(v)] = kForever;
  }
  for (size_t k = n; k-- > 0;) {
    if (!live[k]) continue;
    for (int j = 0; j < tape_op_inputs(ssa[k].op); ++j) {
      const SsaValue v = ssa[k].in[j];
      live[value_instr(v)] = 1;
      slot_live[value_instr(v)][value_slot(v)] = 1;
      if (uses_left[value_instr(v)][value_slot(v)] != kForever) ++uses_left[value_instr(v)][value_slot(v)];
    }
  }
  std::vector<std::vector<uint32_t>> reg(n);
  std::vector<uint32_t> free_regs;
  uint32_t next_reg = 0;
  auto take = [&]() {
    if (!free_regs.empty()) {
      const uint32_t r = free_regs.back();
      free_regs.pop_back();
      return r;
    }
    return next_reg++;
  };
  constexpr uint32_t kUnassigned = ~0u;
  uint32_t discard = kUnassigned;  // sink for outputs nothing reads
  for (size_t k = 0; k < n; ++k) {
    if (!live[k]) continue;
    const SsaInstr& s = ssa[k];
    reg[k].assign(s.nout, kUnassigned);
    for (int j = 0; j < s.nout; ++j) {
      if (slot_live[k][size_t(j)]) {
        reg[k][size_t(j)] = take();
      } else {
        if (discard == kUnassigned) discard = next_reg++;
        reg[k][size_t(j)] = discard;
      }
    }
    Instr ins{s.op};
    ins.order = s.order;
    ins.nout = s.nout;
    ins.imm = s.imm;
    ins.aux = s.aux;
    for (int j = 0; j < tape_op_inputs(s.op); ++j) ins.in[j] = reg[value_instr(s.in[j])][value_slot(s.in[j])];
    if (!has_multi_out(s.op)) {
      ins.dst = reg[k][0];
    } else {
      ins.dst = uint32_t(prog.multi_out.size());
      prog.multi_out.insert(prog.multi_out.end(), reg[k].begin(), reg[k].end());
    }
    prog.code.push_back(ins);
    for (int j = 0; j < tape_op_inputs(s.op); ++j) {
      const SsaValue v = s.in[j];
      uint32_t& left = uses_left[value_instr(v)][value_slot(v)];
      if (left != kForever && --left == 0) free_regs.push_back(reg[value_instr(v)][value_slot(v)]);
    }
  }
  for (SsaValue v : results) prog.outputs.push_back(reg[value_instr(v)][value_slot(v)]);
  prog.register_count = next_reg;
}

bool dump_requested(const char* what) {
  const char* env = std::getenv("FELT_DUMP");
  return env && std::strstr(env, what);
}

std::string dump_ssa(const std::vector<SsaInstr>& code) {
  std::string out;
  char buf[160];
  for (size_t i = 0; i < code.size(); ++i) {
    const SsaInstr& s = code[i];
    std::snprintf(buf, sizeof buf, "  v%zu = %s", i, tape_op_name(s.op));
    out += buf;
    if (s.op == TapeOp::Const || s.op == TapeOp::Input) {
      std::snprintf(buf, sizeof buf, " %.9g", double(s.imm));
      out += buf;
    }
    for (int j = 0; j < tape_op_inputs(s.op); ++j) {
      std::snprintf(buf, sizeof buf, " v%u.%u", value_instr(s.in[j]), value_slot(s.in[j]));
      out += buf;
    }
    if (s.nout > 1) {
      std::snprintf(buf, sizeof buf, "  [order %d, %d outputs]", s.order, s.nout);
      out += buf;
    }
    out += '\n';
  }
  return out;
}

}  // namespace

Tape compile(const std::vector<Field>& roots) {
  Tape prog;
  for (const Field& r : roots) {
    if (!r.valid()) throw Error("cannot evaluate an undefined field");
    prog.root_types.push_back(r.type());
  }
  uint32_t depth = 0;
  for (const Field& r : roots) depth = std::max(depth, r.node()->depth());
  constexpr uint32_t kMaxDepth = 200000;
  if (depth > kMaxDepth)
    throw Error("field expression is nested " + std::to_string(depth) + " levels deep (limit " +
                std::to_string(kMaxDepth) + "); cache an intermediate result with cachewrite");

  auto work = [&] {
    if (dump_requested("graph")) std::fprintf(stderr, "== graph\n%s", dump_graph(roots).c_str());
    const std::vector<Field> expanded = expand_derivatives(roots);
    if (dump_requested("graph"))
      std::fprintf(stderr, "== graph after derivatives\n%s", dump_graph(expanded).c_str());
    Lowerer lowerer(prog);
    std::vector<SsaValue> results;
    for (const Field& r : expanded) {
      const auto v = lowerer.lower_root(r.node());
      for (int i = 0; i < component_count(r.type()); ++i) results.push_back(v[size_t(i)]);
    }
    if (dump_requested("tape"))
      std::fprintf(stderr, "== ssa (%zu instructions)\n%s", lowerer.builder().code().size(),
                   dump_ssa(lowerer.builder().code()).c_str());
    allocate(lowerer.builder().code(), results, prog);
    if (dump_requested("tape")) std::fprintf(stderr, "== tape\n%s", prog.dump().c_str());
  };
  // Each nesting level costs up to a few KiB of stack in the recursive passes (more
  // under sanitizers); the reservation is virtual, touched only as deep as needed.
  if (depth > 256) {
    run_with_stack(size_t(depth) * 16384 + (64u << 20), work);
  } else {
    work();
  }
  return prog;
}

std::string Tape::dump() const {
  std::string out;
  char buf[200];
  for (const Instr& ins : code) {
    if (!has_multi_out(ins.op)) {
      std::snprintf(buf, sizeof buf, "  r%u = %s", ins.dst, tape_op_name(ins.op));
    } else {
      std::string dsts;
      for (int j = 0; j < ins.nout; ++j) {
        if (j) dsts += ',';
        dsts += 'r';
        dsts += std::to_string(multi_out[ins.dst + size_t(j)]);
      }
      std::snprintf(buf, sizeof buf, "  %s = %s", dsts.c_str(), tape_op_name(ins.op));
    }
    out += buf;
    if (ins.op == TapeOp::Const || ins.op == TapeOp::Input) {
      std::snprintf(buf, sizeof buf, " %.9g", double(ins.imm));
      out += buf;
    }
    for (int j = 0; j < tape_op_inputs(ins.op); ++j) out += " r" + std::to_string(ins.in[j]);
    if (ins.op == TapeOp::Leaf) out += "  [" + leaves[ins.aux]->describe() + ", order " + std::to_string(ins.order) + "]";
    out += '\n';
  }
  out += "  outputs:";
  for (uint32_t r : outputs) out += " r" + std::to_string(r);
  out += "\n  " + std::to_string(code.size()) + " instructions, " + std::to_string(register_count) + " registers\n";
  return out;
}

std::string dump_graph(const std::vector<Field>& roots) {
  std::unordered_map<const Node*, int> ids;
  std::string out;
  // Iterative post-order so deep chains print without deep recursion.
  std::vector<std::pair<const Node*, size_t>> stack;
  for (const Field& r : roots) {
    if (!r.valid()) continue;
    stack.push_back({r.node().get(), 0});
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      if (ids.count(node)) {
        stack.pop_back();
        continue;
      }
      if (next < node->children().size()) {
        stack.push_back({node->child(next++).get(), 0});
        continue;
      }
      const int id = int(ids.size());
      ids[node] = id;
      char buf[200];
      std::snprintf(buf, sizeof buf, "  %%%d = %s", id, field_op_name(node->op()));
      out += buf;
      for (const NodeRef& c : node->children()) out += " %" + std::to_string(ids[c.get()]);
      const Payload& p = node->payload();
      switch (node->op()) {
        case FieldOp::Constant: {
          out += " (";
          for (int i = 0; i < component_count(node->type()); ++i) {
            std::snprintf(buf, sizeof buf, "%s%.9g", i ? ", " : "", double(p.values[size_t(i)]));
            out += buf;
          }
          out += ")";
          break;
        }
        case FieldOp::Component:
        case FieldOp::Partial: out += " [" + std::to_string(p.index) + "]"; break;
        case FieldOp::Leaf: out += " [" + p.leaf->describe() + ", order " + std::to_string(p.index) + "]"; break;
        default: break;
      }
      out += std::string(" : ") + field_type_name(node->type()) + "\n";
      stack.pop_back();
    }
  }
  return out;
}

}  // namespace felt
