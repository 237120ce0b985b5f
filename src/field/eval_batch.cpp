// The instruction loops of the batch evaluator.
#include "field/eval_batch.h"

#include <algorithm>
#include <cstring>

#include "field/leaf.h"
#include "field/scalar_ops.h"
#include "util/cpu.h"

namespace felt {

namespace {

constexpr size_t L = BatchEvaluator::kLanes;

template <class F>
inline void unary(float* __restrict d, const float* __restrict a, size_t n, F f) {
  for (size_t i = 0; i < n; ++i) d[i] = f(a[i]);
}
template <class F>
inline void binary(float* __restrict d, const float* __restrict a, const float* __restrict b, size_t n, F f) {
  for (size_t i = 0; i < n; ++i) d[i] = f(a[i], b[i]);
}

// How many instructions write each register (register allocation may give a register
// to several values).
std::vector<int> writes_per_register(const Tape& p) {
  std::vector<int> writes(p.register_count, 0);
  for (const Instr& ins : p.code) {
    if (has_multi_out(ins.op)) {
      for (int j = 0; j < ins.nout; ++j) ++writes[p.multi_out[ins.dst + size_t(j)]];
    } else {
      ++writes[ins.dst];
    }
  }
  return writes;
}

}  // namespace

// A register only a Const writes holds its value for the evaluator's life; one only an
// Input writes is the caller's coordinate array itself (read in place, not copied).
BatchEvaluator::BatchEvaluator(const Tape& program)
    : program_(&program),
      regs_(size_t(program.register_count) * L, 0.0f),
      reads_(program.register_count),
      avx2_(cpu_has_avx2()) {
  const std::vector<int> writes = writes_per_register(program);
  for (uint32_t r = 0; r < program.register_count; ++r) reads_[r] = regs_.data() + size_t(r) * L;
  for (const Instr& ins : program.code) {
    const bool sole = !has_multi_out(ins.op) && writes[ins.dst] == 1;
    if (sole && ins.op == TapeOp::Const) std::fill_n(regs_.data() + size_t(ins.dst) * L, L, ins.imm);
    else if (sole && ins.op == TapeOp::Input) in_place_.push_back({ins.dst, int(ins.imm)});
    else body_.push_back(ins);
  }
}

// The interpreter's loop, inlined into one function per instruction set below: its
// elementwise loops vectorize at the width of the function they land in. Every lane
// computes the same IEEE operation at either width (the build never contracts to FMA,
// and the libm calls and leaves are the same functions), so the bits are the same.
__attribute__((always_inline)) inline void BatchEvaluator::run_body(const float* x, const float* y, const float* z,
                                                                    size_t n) {
  namespace s = scalar_ops;
  float* R = regs_.data();
  const Tape& p = *program_;
  const float* const coordinates[3] = {x, y, z};
  for (const InPlace& in : in_place_) reads_[in.reg] = coordinates[in.coordinate];
  float* outs[64];
  for (const Instr& ins : body_) {
    // For multi-output instructions dst indexes Tape::multi_out, not a register.
    float* d = R + size_t(has_multi_out(ins.op) ? 0 : ins.dst) * L;
    const float* a = reads_[ins.in[0]];
    const float* b = reads_[ins.in[1]];
    const float* c = reads_[ins.in[2]];
    switch (ins.op) {
      case TapeOp::Input: {
        const float* src = ins.imm == 0 ? x : (ins.imm == 1 ? y : z);
        std::memcpy(d, src, n * sizeof(float));
        break;
      }
      case TapeOp::Const: std::fill(d, d + n, ins.imm); break;
      case TapeOp::Add: binary(d, a, b, n, [](float u, float v) { return s::add(u, v); }); break;
      case TapeOp::Sub: binary(d, a, b, n, [](float u, float v) { return s::sub(u, v); }); break;
      case TapeOp::Mul: binary(d, a, b, n, [](float u, float v) { return s::mul(u, v); }); break;
      case TapeOp::Div: binary(d, a, b, n, [](float u, float v) { return s::div(u, v); }); break;
      case TapeOp::Neg: unary(d, a, n, [](float u) { return s::neg(u); }); break;
      case TapeOp::Abs: unary(d, a, n, [](float u) { return s::abs(u); }); break;
      case TapeOp::Sqrt: unary(d, a, n, [](float u) { return s::sqrt(u); }); break;
      case TapeOp::Exp: unary(d, a, n, [](float u) { return s::exp(u); }); break;
      case TapeOp::Log: unary(d, a, n, [](float u) { return s::log(u); }); break;
      case TapeOp::Sin: unary(d, a, n, [](float u) { return s::sin(u); }); break;
      case TapeOp::Acos: unary(d, a, n, [](float u) { return s::acos(u); }); break;
      case TapeOp::Asin: unary(d, a, n, [](float u) { return s::asin(u); }); break;
      case TapeOp::Tan: unary(d, a, n, [](float u) { return s::tan(u); }); break;
      case TapeOp::Floor: unary(d, a, n, [](float u) { return s::floor(u); }); break;
      case TapeOp::Atan2: binary(d, a, b, n, [](float u, float v) { return s::atan2(u, v); }); break;
      case TapeOp::Mod: binary(d, a, b, n, [](float u, float v) { return s::mod(u, v); }); break;
      case TapeOp::Cos: unary(d, a, n, [](float u) { return s::cos(u); }); break;
      case TapeOp::Sign: unary(d, a, n, [](float u) { return s::sign(u); }); break;
      case TapeOp::Mask: unary(d, a, n, [](float u) { return s::mask(u); }); break;
      case TapeOp::Pow: binary(d, a, b, n, [](float u, float v) { return s::pow(u, v); }); break;
      case TapeOp::Min: binary(d, a, b, n, [](float u, float v) { return s::min(u, v); }); break;
      case TapeOp::Max: binary(d, a, b, n, [](float u, float v) { return s::max(u, v); }); break;
      case TapeOp::Select: {
        float* __restrict dd = d;
        for (size_t i = 0; i < n; ++i) dd[i] = s::select(a[i], b[i], c[i]);
        break;
      }
      case TapeOp::Leaf: {
        for (int j = 0; j < ins.nout; ++j) outs[j] = R + size_t(p.multi_out[ins.dst + size_t(j)]) * L;
        p.leaves[ins.aux]->eval(ins.order, a, b, c, n, outs);
        break;
      }
    }
  }
}

void BatchEvaluator::run_baseline(const float* x, const float* y, const float* z, size_t n) { run_body(x, y, z, n); }

__attribute__((target("avx2"))) void BatchEvaluator::run_avx2(const float* x, const float* y, const float* z,
                                                              size_t n) {
  run_body(x, y, z, n);
}

void BatchEvaluator::run(const float* x, const float* y, const float* z, size_t n) {
  if (avx2_) run_avx2(x, y, z, n);
  else run_baseline(x, y, z, n);
}

void BatchEvaluator::eval(const float* x, const float* y, const float* z, size_t n, float* const* out) {
  const Tape& p = *program_;
  for (size_t start = 0; start < n; start += L) {
    const size_t m = std::min(L, n - start);
    run(x + start, y + start, z + start, m);
    for (size_t k = 0; k < p.outputs.size(); ++k) std::memcpy(out[k] + start, reads_[p.outputs[k]], m * sizeof(float));
  }
}

}  // namespace felt
