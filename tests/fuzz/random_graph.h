// Random field expressions for differential testing (in the manner of Halide's
// test/fuzz): seeded expression trees over every field op, noise and caches, built
// into FELT fields, printed as FELT scripts, checked five ways, and minimised when a
// check fails.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "field/field.h"

namespace felt::fuzz {

// One node of a generated expression; `op` names what it builds (see random_graph.cpp).
struct Gen {
  std::string op;
  FieldType type = FieldType::Scalar;
  std::vector<std::shared_ptr<const Gen>> kids;
  float c[9] = {};  // constants (by component)
  int index = 0;    // component, row, seed, cache number
};
using GenRef = std::shared_ptr<const Gen>;

// A random expression of `type` with at most about `size` nodes, from `seed`.
GenRef random_expression(uint64_t seed, FieldType type, int size);

// How each check builds the expression: as written (the builders fold what is
// constant), or "open", every constant c replaced by c + z, z a cache of zeros: c
// exactly, with derivative 0, wherever it is composed, but opaque to every builder and
// to the compiler, so the batch evaluator computes what folding computed.
Field build(const Gen& g, bool open = false);

// The expression as FELT source, with the declarations it needs (caches) in `prelude`.
std::string felt_source(const Gen& g, std::string& prelude);

// The three checks. Each returns "" when it holds, else what went wrong.
// Folding: the folded expression and the open one agree bit for bit at a random point
//   (where the open one is finite: the builders apply x*0 = 0 and x-x = 0 as under
//   -ffinite-math, which a NaN or infinity in the open form does not survive).
std::string check_folding(const Gen& g, uint64_t seed);
// Bounds: the interval evaluator's bounds over a random box contain every batch
//   sample of the box (and say "maybe NaN" where a sample is NaN).
std::string check_bounds(const Gen& g, uint64_t seed);
// Gradients: grad() (exact, by graph rewrite) equals central differences of the batch
//   evaluator wherever the differences are consistent across four step sizes.
std::string check_gradient(const Gen& g, uint64_t seed);
// Regions: a region's bounds (field/region_bounds.h) over a random range of a random,
//   possibly rotated lattice's cells contain the samples at points computed as their
//   consumers compute them (cell centres, to_world of the cells' volume), which lie in
//   the region's padded box.
std::string check_regions(const Gen& g, uint64_t seed);
// Pruning: the tape pruned by its choices over a random box (field/prune.h) gives the
//   full tape's bits, NaN payloads and signed zeros included, at points of the box.
std::string check_pruning(const Gen& g, uint64_t seed);

using Check = std::string (*)(const Gen&, uint64_t);

// The smallest expression, by greedy replacement of subtrees with their own operands
// or constants, that still fails `check` with `seed`.
GenRef minimise(const GenRef& g, Check check, uint64_t seed);

// Counts for the report.
struct Tally {
  uint64_t expressions = 0, failures = 0;
};

// Runs `count` expressions from `seed` through all five checks; failures (minimised,
// as FELT scripts) go to `report`, at most `most_reports` of them.
// Without `gradients`, the gradient check is left out (it is the slowest, and the one
// that meets ill-conditioned expressions: see docs/reliability.md).
Tally run_fuzz(uint64_t seed, uint64_t count, std::string& report, int most_reports = 5, bool gradients = true);

// The compiled backend against the interpreter: `count` expressions from `seed` as the
// roots of one tape (one compile), at 64 random points and the special values, bit for
// bit; failures (each expression whose outputs differ, as a FELT script) go to `report`.
Tally run_compiled(uint64_t seed, uint64_t count, std::string& report);

}  // namespace felt::fuzz
