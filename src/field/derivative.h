// The derivative pass: rewrites every Partial node into a derivative-free graph.
#pragma once

#include <vector>

#include "field/field.h"

namespace felt {

// Returns the roots with all Partial nodes replaced by their symbolic derivatives:
// exact for procedural ops (chain rule through compose), the interpolant's derivative
// for cache samples, and central differences of a leaf's highest exact derivative beyond
// it (Leaf::max_order: second derivatives of caches, third of noise). Work and memory are linear in the
// graph size: each (node, axis) pair is differentiated once.
std::vector<Field> expand_derivatives(const std::vector<Field>& roots);

}  // namespace felt
