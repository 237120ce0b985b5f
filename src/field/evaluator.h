// The evaluator interface: what runs a compiled tape, over points or over boxes. The
// tape interpreters (eval_batch, eval_interval) implement it today; a JIT can implement
// it later and be chosen in one place, the factories below, which every consumer
// (cachewrite, probes, the renderer, empty-space classification) calls.
//
// Gradients need no third kind of evaluator: grad() is a graph rewrite before lowering,
// so the tape of {f, grad(f)} gives values and exact gradients on any point evaluator,
// sharing the work of leaves (a noise value and its gradient are one evaluation).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>

#include "field/tape.h"
#include "math/interval.h"

namespace felt {

enum class Choice : uint8_t;

class PointEvaluator {
 public:
  virtual ~PointEvaluator() = default;
  // out[k] receives n floats of output component k (Tape::outputs order). A point's
  // result never depends on the other points, so any batching gives the same bits.
  virtual void eval(const float* x, const float* y, const float* z, size_t n, float* const* out) = 0;
  // About what an instruction costs per point, relative to the interpreter's: consumers
  // choosing between a long tape here and a shorter one elsewhere weigh by it.
  virtual double relative_cost() const { return 1.0; }
};

class BoxEvaluator {
 public:
  virtual ~BoxEvaluator() = default;
  // out[k] bounds output component k over the box x * y * z. With `choices` (one per
  // instruction of the tape), also what each instruction reduces to over the box
  // (field/prune.h), for pruning the tape there.
  virtual void eval(Interval x, Interval y, Interval z, Bound* out, Choice* choices) = 0;
  void eval(Interval x, Interval y, Interval z, Bound* out) { eval(x, y, z, out, nullptr); }
};

// Evaluators of `tape` for one thread each; the tape must outlive them.
std::unique_ptr<PointEvaluator> make_point_evaluator(const Tape& tape);
// The same for a consumer that knows about how many points it will evaluate (all its
// threads together): with FELT_BACKEND=auto (the default) a long, arithmetic-heavy tape
// over enough points gets the compiled backend (field/compiled.h, docs/engine.md#the-compiled-backend:
// at least 500 instructions, leaves under 1 in 16 of them, and points x instructions at
// least 2e9, about a second of interpreting, which repays the compile).
std::unique_ptr<PointEvaluator> make_point_evaluator(const Tape& tape, double points);

// Which backend make_point_evaluator gives: FELT_BACKEND=interp|compiled forces one,
// anything else (or nothing) is Auto; set_backend overrides the environment (benchmarks
// compare both in one process). Results are the same bits either way (field/compiled.h).
enum class Backend { Interp, Compiled, Auto };
Backend backend();
void set_backend(Backend b);
std::unique_ptr<BoxEvaluator> make_box_evaluator(const Tape& tape);

// One thread's evaluators of several tapes (a full tape and those pruned from it for
// regions), each made on first use; the tapes must outlive them.
template <class Evaluator, std::unique_ptr<Evaluator> (*make)(const Tape&)>
class EvaluatorsByTape {
 public:
  Evaluator& of(const Tape& t) {
    std::unique_ptr<Evaluator>& e = by_tape_[&t];
    if (!e) e = make(t);
    return *e;
  }

 private:
  std::unordered_map<const Tape*, std::unique_ptr<Evaluator>> by_tape_;
};
using PointEvaluators = EvaluatorsByTape<PointEvaluator, make_point_evaluator>;
using BoxEvaluators = EvaluatorsByTape<BoxEvaluator, make_box_evaluator>;

}  // namespace felt
