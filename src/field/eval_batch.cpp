// The instruction loops of the batch evaluator.
#include "field/eval_batch.h"

#include <algorithm>
#include <cstring>

#include "field/leaf.h"
#include "field/scalar_ops.h"

namespace felt {

namespace {

constexpr size_t L = BatchEvaluator::kLanes;

template <class F>
inline void unary(float* __restrict d, const float* __restrict a, F f) {
  for (size_t i = 0; i < L; ++i) d[i] = f(a[i]);
}
template <class F>
inline void binary(float* __restrict d, const float* __restrict a, const float* __restrict b, F f) {
  for (size_t i = 0; i < L; ++i) d[i] = f(a[i], b[i]);
}

}  // namespace

BatchEvaluator::BatchEvaluator(const Tape& program)
    : program_(&program), regs_(size_t(program.register_count) * L, 0.0f) {}

void BatchEvaluator::run(const float* x, const float* y, const float* z) {
  namespace s = scalar_ops;
  float* R = regs_.data();
  const Tape& p = *program_;
  float* outs[64];
  for (const Instr& ins : p.code) {
    // For multi-output instructions dst indexes Tape::multi_out, not a register.
    float* d = R + size_t(has_multi_out(ins.op) ? 0 : ins.dst) * L;
    const float* a = R + size_t(ins.in[0]) * L;
    const float* b = R + size_t(ins.in[1]) * L;
    const float* c = R + size_t(ins.in[2]) * L;
    switch (ins.op) {
      case TapeOp::Input: {
        const float* src = ins.imm == 0 ? x : (ins.imm == 1 ? y : z);
        std::memcpy(d, src, L * sizeof(float));
        break;
      }
      case TapeOp::Const: std::fill(d, d + L, ins.imm); break;
      case TapeOp::Add: binary(d, a, b, [](float u, float v) { return s::add(u, v); }); break;
      case TapeOp::Sub: binary(d, a, b, [](float u, float v) { return s::sub(u, v); }); break;
      case TapeOp::Mul: binary(d, a, b, [](float u, float v) { return s::mul(u, v); }); break;
      case TapeOp::Div: binary(d, a, b, [](float u, float v) { return s::div(u, v); }); break;
      case TapeOp::Neg: unary(d, a, [](float u) { return s::neg(u); }); break;
      case TapeOp::Abs: unary(d, a, [](float u) { return s::abs(u); }); break;
      case TapeOp::Sqrt: unary(d, a, [](float u) { return s::sqrt(u); }); break;
      case TapeOp::Exp: unary(d, a, [](float u) { return s::exp(u); }); break;
      case TapeOp::Log: unary(d, a, [](float u) { return s::log(u); }); break;
      case TapeOp::Sin: unary(d, a, [](float u) { return s::sin(u); }); break;
      case TapeOp::Acos: unary(d, a, [](float u) { return s::acos(u); }); break;
      case TapeOp::Asin: unary(d, a, [](float u) { return s::asin(u); }); break;
      case TapeOp::Tan: unary(d, a, [](float u) { return s::tan(u); }); break;
      case TapeOp::Floor: unary(d, a, [](float u) { return s::floor(u); }); break;
      case TapeOp::Atan2: binary(d, a, b, [](float u, float v) { return s::atan2(u, v); }); break;
      case TapeOp::Mod: binary(d, a, b, [](float u, float v) { return s::mod(u, v); }); break;
      case TapeOp::Cos: unary(d, a, [](float u) { return s::cos(u); }); break;
      case TapeOp::Sign: unary(d, a, [](float u) { return s::sign(u); }); break;
      case TapeOp::Mask: unary(d, a, [](float u) { return s::mask(u); }); break;
      case TapeOp::Pow: binary(d, a, b, [](float u, float v) { return s::pow(u, v); }); break;
      case TapeOp::Min: binary(d, a, b, [](float u, float v) { return s::min(u, v); }); break;
      case TapeOp::Max: binary(d, a, b, [](float u, float v) { return s::max(u, v); }); break;
      case TapeOp::Select: {
        float* __restrict dd = d;
        for (size_t i = 0; i < L; ++i) dd[i] = s::select(a[i], b[i], c[i]);
        break;
      }
      case TapeOp::Leaf: {
        for (int j = 0; j < ins.nout; ++j) outs[j] = R + size_t(p.multi_out[ins.dst + size_t(j)]) * L;
        p.leaves[ins.aux]->eval(ins.order, a, b, c, L, outs);
        break;
      }
    }
  }
}

void BatchEvaluator::eval(const float* x, const float* y, const float* z, size_t n, float* const* out) {
  const Tape& p = *program_;
  alignas(64) float bx[L], by[L], bz[L];
  for (size_t start = 0; start < n; start += L) {
    const size_t m = std::min(L, n - start);
    const float *px = x + start, *py = y + start, *pz = z + start;
    if (m < L) {
      // Pad a short batch by repeating its first point, so every lane computes on a
      // real position (no reads of uninitialised memory, no spurious NaN traps).
      std::copy(px, px + m, bx);
      std::copy(py, py + m, by);
      std::copy(pz, pz + m, bz);
      std::fill(bx + m, bx + L, px[0]);
      std::fill(by + m, by + L, py[0]);
      std::fill(bz + m, bz + L, pz[0]);
      px = bx;
      py = by;
      pz = bz;
    }
    run(px, py, pz);
    for (size_t k = 0; k < p.outputs.size(); ++k)
      std::memcpy(out[k] + start, regs_.data() + size_t(p.outputs[k]) * L, m * sizeof(float));
  }
}

}  // namespace felt
