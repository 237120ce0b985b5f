// The batch evaluator: runs a program over structure-of-arrays batches of points.
#pragma once

#include <cstddef>
#include <vector>

#include "field/evaluator.h"
#include "field/tape.h"

namespace felt {

// Holds the register file for one thread. Evaluates any number of points, kLanes at a
// time; each instruction is one tight loop over the lanes, as many as the batch has (a
// short last batch computes no padding). Constants that nothing overwrites are filled
// into their registers once, when the evaluator is made, not every batch. Results for a
// point never depend on the other points in its batch, so any batching gives the same
// bits.
class BatchEvaluator final : public PointEvaluator {
 public:
  static constexpr size_t kLanes = 128;

  explicit BatchEvaluator(const Tape& program);
  BatchEvaluator(const BatchEvaluator&) = delete;  // reads_ points into its own registers
  BatchEvaluator& operator=(const BatchEvaluator&) = delete;

  // out[k] receives n floats of output component k (Tape::outputs order).
  void eval(const float* x, const float* y, const float* z, size_t n, float* const* out) override;

  const Tape& program() const { return *program_; }

 private:
  // The tape over n <= kLanes points, with the widest loops the CPU allows.
  void run(const float* x, const float* y, const float* z, size_t n);
  void run_body(const float* x, const float* y, const float* z, size_t n);
  void run_baseline(const float* x, const float* y, const float* z, size_t n);
  void run_avx2(const float* x, const float* y, const float* z, size_t n);

  const Tape* program_;
  std::vector<Instr> body_;  // the tape without its hoisted constants and in-place inputs
  std::vector<float> regs_;
  std::vector<const float*> reads_;  // where each register is read: regs_, or a coordinate array
  struct InPlace {
    uint32_t reg;
    int coordinate;  // 0, 1, 2: x, y, z
  };
  std::vector<InPlace> in_place_;
  bool avx2_;  // run_avx2 (FELT_SIMD=scalar or a CPU without AVX2: run_baseline)
};

}  // namespace felt
