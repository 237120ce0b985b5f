// Tapes specialised to a region of space (after Fidget and libfive): where a region's
// bounds decide a min, max, select, abs, sign or mask, the region's tape keeps only the
// branch taken, and what only the other branch needed goes with it
// (docs/engine.md#pruned-tapes).
//
// Same bits as the full tape, by construction: a decision is taken only where the
// instruction's own definition (field/tape_ops.def) returns that operand, or that
// constant, bit for bit at every point the bounds cover, NaN and signed zeros included
// (the rules in prune.cpp say why, one by one). The rewrite folds nothing and applies
// no algebraic identity (x + 0 = x is not bit-exact for x = -0): every instruction it
// keeps computes what it computed.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "field/tape.h"
#include "math/interval.h"

namespace felt {

// What one instruction reduces to over a region.
enum class Choice : uint8_t {
  Keep,      // nothing decided
  First,     // its first operand (min, max, abs of a positive)
  Second,    // its second operand (min, max, select's "then")
  Third,     // select's "else"
  Negated,   // minus its operand (abs of a negative)
  Zero,      // the constant +0 (sign of zero, mask of a negative)
  One,       // 1 (sign of a positive, mask of a non-negative)
  MinusOne,  // -1 (sign of a negative)
};

// The ops a region's bounds may decide; every other op is always kept. Inline: the
// interval evaluator asks it for every instruction of every region.
constexpr bool decidable(TapeOp op) {
  return op == TapeOp::Min || op == TapeOp::Max || op == TapeOp::Select || op == TapeOp::Abs || op == TapeOp::Sign ||
         op == TapeOp::Mask;
}

// The decision the operands' bounds allow for an instruction (Keep for ops that never
// branch). Only the first two operands' bounds matter: select decides on its first.
Choice decide(TapeOp op, const Bound& a, const Bound& b);

// The tape with each decided instruction replaced by what it reduces to, then dead code
// removed and registers allocated afresh. `choices` has one entry per instruction of
// `tape`. The result has its own SSA, so it may be pruned again over a smaller region.
Tape prune(const Tape& tape, const std::vector<Choice>& choices);

// Whether consumers prune tapes per region: on unless FELT_PRUNE=0 (benchmarks compare
// both; results are the same bits either way).
bool pruning_enabled();
void set_pruning_enabled(bool on);

// The pruned tapes of one tape, kept for as long as the regions that use them: built
// by whichever thread asks, each region its own (regions rarely share a set of
// choices, and hashing the choices cost more than it saved).
class PrunedTapes {
 public:
  // The tape for `choices` over `from`'s instructions (a full tape or one of ours): `from`
  // itself when under one instruction in 64 is decided, or pruning saves under a tenth.
  const Tape* specialise(const Tape* from, const std::vector<Choice>& choices);
  size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<const Tape>> tapes_;
};

}  // namespace felt
