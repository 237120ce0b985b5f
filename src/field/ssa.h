// Scalar SSA under construction: value numbering, constant folding and algebraic
// simplification happen as instructions are emitted.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "field/tape.h"

namespace felt {

// A value is (instruction, output slot), packed as instr << 6 | slot.
using SsaValue = uint32_t;
constexpr SsaValue make_value(uint32_t instr, uint32_t slot) { return instr << 6 | slot; }
constexpr uint32_t value_instr(SsaValue v) { return v >> 6; }
constexpr uint32_t value_slot(SsaValue v) { return v & 63; }

struct SsaInstr {
  TapeOp op;
  uint8_t order = 0;
  uint16_t nout = 1;
  SsaValue in[3] = {0, 0, 0};
  float imm = 0;
  uint32_t aux = 0;
};

// What lowering produces and the later passes transform: the instructions, and the
// values that are the roots' results, root by root, component by component.
struct SsaProgram {
  std::vector<SsaInstr> code;
  std::vector<SsaValue> results;
};

class SsaBuilder {
 public:
  // A value names its instruction in 26 bits (make_value), so a program holds at most
  // 2^26 instructions; `max_instructions` may lower that (tests do).
  static constexpr uint32_t kMaxInstructions = 1u << 26;
  explicit SsaBuilder(uint32_t max_instructions = kMaxInstructions) : max_instructions_(max_instructions) {}

  SsaValue input(int axis);
  SsaValue constant(float v);
  // Elementwise op with 1-3 inputs; folded or simplified where possible.
  SsaValue op(TapeOp op, SsaValue a, SsaValue b = 0, SsaValue c = 0);
  // A Leaf at position p with at least `order`: returns the instruction. An existing
  // instruction at the same position is reused and raised to `order` in place, so a
  // value and its gradient share one evaluation. `nout` is the output count at `order`.
  uint32_t multi(TapeOp op, const SsaValue p[3], uint32_t aux, int order, int nout);

  const std::vector<SsaInstr>& code() const { return code_; }
  bool is_const(SsaValue v, float* out = nullptr) const;

 private:
  struct Key {
    TapeOp op;
    SsaValue a, b, c;
    uint32_t imm_bits, aux;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const;
  };
  SsaValue emit(const Key& key, const SsaInstr& ins);

  uint32_t max_instructions_;
  std::vector<SsaInstr> code_;
  std::unordered_map<Key, uint32_t, KeyHash> numbering_;
};

}  // namespace felt
