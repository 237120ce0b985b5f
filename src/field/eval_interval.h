// The interval evaluator (docs/engine.md#the-interval-evaluator): the same program over an axis-aligned box of
// positions returns guaranteed bounds of every output. Used to skip empty space.
#pragma once

#include <vector>

#include "field/evaluator.h"
#include "field/tape.h"
#include "math/interval.h"

namespace felt {

class IntervalEvaluator final : public BoxEvaluator {
 public:
  explicit IntervalEvaluator(const Tape& program);

  // out[k] bounds output component k (Tape::outputs order) over x * y * z.
  using BoxEvaluator::eval;
  void eval(Interval x, Interval y, Interval z, Bound* out, Choice* choices) override;

 private:
  const Tape* program_;
  std::vector<Bound> regs_;
};

}  // namespace felt
