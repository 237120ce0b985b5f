// A lowered field program: a linear tape of scalar instructions over registers.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "field/field.h"

namespace felt {

struct SsaProgram;

enum class TapeOp : unsigned char {
#define FELT_TAPE_OP(name, inputs, doc) name,
#include "field/tape_ops.def"
#undef FELT_TAPE_OP
};

const char* tape_op_name(TapeOp op);
// A Leaf instruction writes a variable number of outputs, listed in Tape::multi_out.
constexpr bool has_multi_out(TapeOp op) { return op == TapeOp::Leaf; }
// Inline: the passes over tapes (register allocation, pruning per region) ask it for
// every instruction.
constexpr int tape_op_inputs(TapeOp op) {
  switch (op) {
#define FELT_TAPE_OP(name, inputs, doc) \
  case TapeOp::name:                    \
    return inputs;
#include "field/tape_ops.def"
#undef FELT_TAPE_OP
  }
  return 0;
}

struct Instr {
  TapeOp op;
  uint8_t order = 0;           // derivative order of a Leaf
  uint16_t nout = 1;           // outputs; more than one only for a Leaf
  uint32_t in[3] = {0, 0, 0};  // input registers
  uint32_t dst = 0;            // output register, or for a Leaf the index of the first of its
                               // nout registers in Tape::multi_out
  float imm = 0;               // Const value, Input axis
  uint32_t aux = 0;            // index into Tape::leaves
};

// Immutable after compile(); evaluators on many threads may share one.
class Tape {
 public:
  std::vector<Instr> code;
  std::vector<uint32_t> multi_out;  // output registers of multi-output instructions
  uint32_t register_count = 0;
  // Registers holding the result, root by root, component by component.
  std::vector<uint32_t> outputs;
  std::vector<FieldType> root_types;
  std::vector<std::shared_ptr<const Leaf>> leaves;
  // The live SSA the code was allocated from, instruction k for code[k]: what pruning
  // (field/prune.h) rewrites into a shorter tape for a region.
  std::shared_ptr<const SsaProgram> ssa;

  size_t output_count() const { return outputs.size(); }
  // Whether any output depends on the query point (else every point gives the same).
  bool reads_position() const {
    for (const Instr& i : code)
      if (i.op == TapeOp::Input) return true;
    return false;
  }
  std::string dump() const;
};

// Compiles a set of fields into one tape, so work they share is done once. The passes
// (field/compile.cpp): derivatives, lowering to scalar SSA (constant folding, algebraic
// simplification, value numbering), dead code, register allocation. FELT_DUMP names
// the stages to print to stderr after their pass: graph, derivatives, ssa, dce, tape,
// or all.
Tape compile(const std::vector<Field>& roots);

}  // namespace felt
