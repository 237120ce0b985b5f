// The dead-code pass: drops the instructions no result depends on.
#pragma once

#include "field/ssa.h"

namespace felt {

// Keeps the instructions the results reach, in order, and renumbers their values. (An
// unread output slot of a live Leaf instruction stays: the allocator sinks it.)
void eliminate_dead_code(SsaProgram& program);

}  // namespace felt
