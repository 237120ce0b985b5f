// Dead-code elimination by one backward sweep from the results.
#include "field/dead_code.h"

namespace felt {

void eliminate_dead_code(SsaProgram& p) {
  const size_t n = p.code.size();
  std::vector<uint8_t> live(n, 0);
  for (SsaValue v : p.results) live[value_instr(v)] = 1;
  for (size_t k = n; k-- > 0;)
    if (live[k])
      for (int j = 0; j < tape_op_inputs(p.code[k].op); ++j) live[value_instr(p.code[k].in[j])] = 1;
  std::vector<uint32_t> index(n, 0);
  std::vector<SsaInstr> kept;
  auto renumber = [&](SsaValue v) { return make_value(index[value_instr(v)], value_slot(v)); };
  for (size_t k = 0; k < n; ++k) {
    if (!live[k]) continue;
    index[k] = uint32_t(kept.size());
    SsaInstr ins = p.code[k];
    for (int j = 0; j < tape_op_inputs(ins.op); ++j) ins.in[j] = renumber(ins.in[j]);
    kept.push_back(ins);
  }
  for (SsaValue& v : p.results) v = renumber(v);
  p.code = std::move(kept);
}

}  // namespace felt
