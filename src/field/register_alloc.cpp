// Linear-scan register allocation of live SSA.
#include "field/register_alloc.h"

namespace felt {

void allocate_registers(const SsaProgram& program, Tape& tape) {
  const std::vector<SsaInstr>& ssa = program.code;
  const size_t n = ssa.size();
  // Per output slot, flat: instruction k's slots start at first[k]. Flat arrays, kept
  // per thread: pruning allocates a tape per region, so this pass runs thousands of
  // times a cachewrite, and allocating its scratch cost as much as the pass.
  struct Scratch {
    std::vector<uint32_t> first, uses_left, reg, free_regs;
    std::vector<uint8_t> slot_read;
  };
  thread_local Scratch scratch;
  std::vector<uint32_t>& first = scratch.first;
  first.resize(n + 1);
  first[0] = 0;
  for (size_t i = 0; i < n; ++i) first[i + 1] = first[i] + ssa[i].nout;
  auto slot = [&](SsaValue v) { return size_t(first[value_instr(v)] + value_slot(v)); };
  // Uses of each output slot still to come; results are read after the tape, forever.
  constexpr uint32_t kForever = 1u << 30;
  std::vector<uint32_t>& uses_left = scratch.uses_left;
  std::vector<uint8_t>& slot_read = scratch.slot_read;
  uses_left.assign(first[n], 0);
  slot_read.assign(first[n], 0);
  for (SsaValue v : program.results) {
    slot_read[slot(v)] = 1;
    uses_left[slot(v)] = kForever;
  }
  for (const SsaInstr& s : ssa)
    for (int j = 0; j < tape_op_inputs(s.op); ++j) {
      const size_t q = slot(s.in[j]);
      slot_read[q] = 1;
      if (uses_left[q] != kForever) ++uses_left[q];
    }
  constexpr uint32_t kUnassigned = ~0u;
  std::vector<uint32_t>& reg = scratch.reg;
  reg.assign(first[n], kUnassigned);
  std::vector<uint32_t>& free_regs = scratch.free_regs;
  free_regs.clear();
  uint32_t next_reg = 0;
  auto take = [&]() {
    if (!free_regs.empty()) {
      const uint32_t r = free_regs.back();
      free_regs.pop_back();
      return r;
    }
    return next_reg++;
  };
  uint32_t sink = kUnassigned;  // for outputs nothing reads
  tape.code.reserve(tape.code.size() + n);
  for (size_t k = 0; k < n; ++k) {
    const SsaInstr& s = ssa[k];
    for (uint32_t q = first[k]; q < first[k + 1]; ++q) {
      if (slot_read[q]) {
        reg[q] = take();
      } else {
        if (sink == kUnassigned) sink = next_reg++;
        reg[q] = sink;
      }
    }
    // Built in place: a local Instr written field by field, then copied whole, stalled
    // on store forwarding (half this pass's time, where pruning calls it per region).
    Instr& ins = tape.code.emplace_back();
    ins.op = s.op;
    ins.order = s.order;
    ins.nout = s.nout;
    ins.imm = s.imm;
    ins.aux = s.aux;
    for (int j = 0; j < tape_op_inputs(s.op); ++j) ins.in[j] = reg[slot(s.in[j])];
    if (!has_multi_out(s.op)) {
      ins.dst = reg[first[k]];
    } else {
      ins.dst = uint32_t(tape.multi_out.size());
      tape.multi_out.insert(tape.multi_out.end(), reg.begin() + first[k], reg.begin() + first[k + 1]);
    }
    for (int j = 0; j < tape_op_inputs(s.op); ++j) {
      const size_t q = slot(s.in[j]);
      if (uses_left[q] != kForever && --uses_left[q] == 0) free_regs.push_back(reg[q]);
    }
  }
  for (SsaValue v : program.results) tape.outputs.push_back(reg[slot(v)]);
  tape.register_count = next_reg;
}

}  // namespace felt
