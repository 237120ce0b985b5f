// Linear-scan register allocation of live SSA.
#include "field/register_alloc.h"

namespace felt {

void allocate_registers(const SsaProgram& program, Tape& tape) {
  const std::vector<SsaInstr>& ssa = program.code;
  const size_t n = ssa.size();
  // Uses of each output slot still to come; results are read after the tape, forever.
  constexpr uint32_t kForever = 1u << 30;
  std::vector<std::vector<uint32_t>> uses_left(n);
  std::vector<std::vector<uint8_t>> slot_read(n);
  for (size_t i = 0; i < n; ++i) {
    uses_left[i].assign(ssa[i].nout, 0);
    slot_read[i].assign(ssa[i].nout, 0);
  }
  for (SsaValue v : program.results) {
    slot_read[value_instr(v)][value_slot(v)] = 1;
    uses_left[value_instr(v)][value_slot(v)] = kForever;
  }
  for (const SsaInstr& s : ssa)
    for (int j = 0; j < tape_op_inputs(s.op); ++j) {
      const SsaValue v = s.in[j];
      slot_read[value_instr(v)][value_slot(v)] = 1;
      if (uses_left[value_instr(v)][value_slot(v)] != kForever) ++uses_left[value_instr(v)][value_slot(v)];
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
  uint32_t sink = kUnassigned;  // for outputs nothing reads
  for (size_t k = 0; k < n; ++k) {
    const SsaInstr& s = ssa[k];
    reg[k].assign(s.nout, kUnassigned);
    for (int j = 0; j < s.nout; ++j) {
      if (slot_read[k][size_t(j)]) {
        reg[k][size_t(j)] = take();
      } else {
        if (sink == kUnassigned) sink = next_reg++;
        reg[k][size_t(j)] = sink;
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
      ins.dst = uint32_t(tape.multi_out.size());
      tape.multi_out.insert(tape.multi_out.end(), reg[k].begin(), reg[k].end());
    }
    tape.code.push_back(ins);
    for (int j = 0; j < tape_op_inputs(s.op); ++j) {
      const SsaValue v = s.in[j];
      uint32_t& left = uses_left[value_instr(v)][value_slot(v)];
      if (left != kForever && --left == 0) free_regs.push_back(reg[value_instr(v)][value_slot(v)]);
    }
  }
  for (SsaValue v : program.results) tape.outputs.push_back(reg[value_instr(v)][value_slot(v)]);
  tape.register_count = next_reg;
}

}  // namespace felt
