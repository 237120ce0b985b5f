// Which evaluators run tapes: the tape interpreters (the place a JIT would plug in).
#include "field/evaluator.h"

#include "field/eval_batch.h"
#include "field/eval_interval.h"

namespace felt {

std::unique_ptr<PointEvaluator> make_point_evaluator(const Tape& tape) {
  return std::make_unique<BatchEvaluator>(tape);
}

std::unique_ptr<BoxEvaluator> make_box_evaluator(const Tape& tape) { return std::make_unique<IntervalEvaluator>(tape); }

}  // namespace felt
