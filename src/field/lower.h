// The lowering pass: field graphs (derivatives already expanded) to scalar SSA.
#pragma once

#include <vector>

#include "field/field.h"
#include "field/leaf.h"
#include "field/ssa.h"

namespace felt {

// Vectors and matrices become their components; compose is lowered by position
// contexts (the inner graph lowered again at the composed position, memoised per node
// and context), so a 1000-step advection chain is one pass. Leaves are numbered into
// `leaves` (the tape's leaf table), each (leaf, position) one instruction.
SsaProgram lower_to_ssa(const std::vector<Field>& roots, std::vector<LeafRef>& leaves);

}  // namespace felt
