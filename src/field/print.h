// Printers of each stage of compilation, for FELT_DUMP and tests.
#pragma once

#include <string>
#include <vector>

#include "field/field.h"
#include "field/ssa.h"

namespace felt {

// A field graph, one node per line in dependency order ("%3 = Add %1 %2 : scalarfield").
std::string dump_graph(const std::vector<Field>& roots);
// SSA: one instruction per line, values as v<instruction>.<slot>.
std::string dump_ssa(const SsaProgram& program);
// (Tape::dump prints the register-allocated tape.)

}  // namespace felt
