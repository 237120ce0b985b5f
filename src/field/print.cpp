// The printers: graph, SSA and tape as text.
#include "field/print.h"

#include <cstdio>
#include <unordered_map>

#include "field/leaf.h"
#include "field/tape.h"

namespace felt {

std::string dump_ssa(const SsaProgram& program) {
  const std::vector<SsaInstr>& code = program.code;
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
  out += "  results:";
  for (SsaValue v : program.results) out += " v" + std::to_string(value_instr(v)) + "." + std::to_string(value_slot(v));
  return out + "\n  " + std::to_string(code.size()) + " instructions\n";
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
    if (ins.op == TapeOp::Leaf)
      out += "  [" + leaves[ins.aux]->describe() + ", order " + std::to_string(ins.order) + "]";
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
      // The payload, for the ops that have one.
      if (node->op() == FieldOp::Constant) {
        out += " (";
        for (int i = 0; i < component_count(node->type()); ++i) {
          std::snprintf(buf, sizeof buf, "%s%.9g", i ? ", " : "", double(p.values[size_t(i)]));
          out += buf;
        }
        out += ")";
      } else if (node->op() == FieldOp::Component || node->op() == FieldOp::Partial) {
        out += " [" + std::to_string(p.index) + "]";
      } else if (node->op() == FieldOp::Leaf) {
        out += " [" + p.leaf->describe() + ", order " + std::to_string(p.index) + "]";
      }
      out += std::string(" : ") + field_type_name(node->type()) + "\n";
      stack.pop_back();
    }
  }
  return out;
}

}  // namespace felt
