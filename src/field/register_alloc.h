// The register-allocation pass: SSA to the tape the evaluators run.
#pragma once

#include "field/ssa.h"
#include "field/tape.h"

namespace felt {

// Linear scan over live SSA (run eliminate_dead_code first): a register is freed after
// its value's last use. An instruction's outputs get registers before its inputs are
// released, so an output never aliases an input (the evaluator's loops rely on that to
// vectorise); unread outputs of a Leaf share one sink register.
void allocate_registers(const SsaProgram& program, Tape& tape);

}  // namespace felt
