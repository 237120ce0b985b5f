// SsaValue numbering with folding: the CSE and constant-folding passes of the lowering.
#include "field/ssa.h"

#include <cstring>
#include <string>
#include <utility>

#include "field/scalar_ops.h"
#include "util/error.h"

namespace felt {

namespace {

uint32_t bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

bool commutative(TapeOp op) { return op == TapeOp::Add || op == TapeOp::Mul; }

float fold(TapeOp op, float a, float b, float c) {
  namespace s = scalar_ops;
  switch (op) {
    case TapeOp::Add: return s::add(a, b);
    case TapeOp::Sub: return s::sub(a, b);
    case TapeOp::Mul: return s::mul(a, b);
    case TapeOp::Div: return s::div(a, b);
    case TapeOp::Neg: return s::neg(a);
    case TapeOp::Abs: return s::abs(a);
    case TapeOp::Sqrt: return s::sqrt(a);
    case TapeOp::Exp: return s::exp(a);
    case TapeOp::Log: return s::log(a);
    case TapeOp::Sin: return s::sin(a);
    case TapeOp::Acos: return s::acos(a);
    case TapeOp::Asin: return s::asin(a);
    case TapeOp::Tan: return s::tan(a);
    case TapeOp::Floor: return s::floor(a);
    case TapeOp::Atan2: return s::atan2(a, b);
    case TapeOp::Mod: return s::mod(a, b);
    case TapeOp::Cos: return s::cos(a);
    case TapeOp::Sign: return s::sign(a);
    case TapeOp::Mask: return s::mask(a);
    case TapeOp::Pow: return s::pow(a, b);
    case TapeOp::Min: return s::min(a, b);
    case TapeOp::Max: return s::max(a, b);
    case TapeOp::Select: return s::select(a, b, c);
    case TapeOp::Input:
    case TapeOp::Const:
    case TapeOp::Leaf: break;
  }
  FELT_ASSERT(false);
}

}  // namespace

size_t SsaBuilder::KeyHash::operator()(const Key& k) const {
  size_t h = size_t(k.op);
  for (uint32_t v : {k.a, k.b, k.c, k.imm_bits, k.aux}) h = h * 0x100000001b3ULL ^ v;
  return h;
}

SsaValue SsaBuilder::emit(const Key& key, const SsaInstr& ins) {
  auto [it, inserted] = numbering_.emplace(key, uint32_t(code_.size()));
  if (inserted) {
    // Lowering's budget counts graph nodes, and one node may emit dozens of instructions
    // (a matrix product 45): with a large memory limit the budget allows more than a
    // value can name. That is the user's field being too large, not a broken invariant.
    if (code_.size() >= max_instructions_) {
      numbering_.erase(it);
      throw Error("the field is too large to compile: it lowers to more than " + std::to_string(max_instructions_) +
                  " instructions. compose() of a field with itself in a loop doubles it each time; cache an "
                  "intermediate result with cachewrite");
    }
    code_.push_back(ins);
  }
  return make_value(it->second, 0);
}

bool SsaBuilder::is_const(SsaValue v, float* out) const {
  const SsaInstr& ins = code_[value_instr(v)];
  if (ins.op != TapeOp::Const) return false;
  if (out) *out = ins.imm;
  return true;
}

SsaValue SsaBuilder::input(int axis) {
  SsaInstr ins{TapeOp::Input};
  ins.imm = float(axis);
  return emit({TapeOp::Input, 0, 0, 0, bits(ins.imm), 0}, ins);
}

SsaValue SsaBuilder::constant(float v) {
  SsaInstr ins{TapeOp::Const};
  ins.imm = v;
  return emit({TapeOp::Const, 0, 0, 0, bits(v), 0}, ins);
}

SsaValue SsaBuilder::op(TapeOp op, SsaValue a, SsaValue b, SsaValue c) {
  const int n = tape_op_inputs(op);
  float ca = 0, cb = 0, cc = 0;
  const bool ka = is_const(a, &ca), kb = n >= 2 && is_const(b, &cb), kc = n >= 3 && is_const(c, &cc);
  if (ka && (n < 2 || kb) && (n < 3 || kc)) return constant(fold(op, ca, cb, cc));
  // Algebraic identities. x*0 = 0 and x-x = 0 assume a finite x, as compilers do under
  // -ffinite-math; they are what makes symbolic derivatives of constants vanish. There
  // is no 0/x = 0: that is wrong for finite x too (0/0 is NaN).
  switch (op) {
    case TapeOp::Add:
      if (ka && ca == 0) return b;
      if (kb && cb == 0) return a;
      break;
    case TapeOp::Sub:
      if (kb && cb == 0) return a;
      if (a == b) return constant(0);
      if (ka && ca == 0) return this->op(TapeOp::Neg, b);
      break;
    case TapeOp::Mul:
      if ((ka && ca == 0) || (kb && cb == 0)) return constant(0);
      if (ka && ca == 1) return b;
      if (kb && cb == 1) return a;
      if (ka && ca == -1) return this->op(TapeOp::Neg, b);
      if (kb && cb == -1) return this->op(TapeOp::Neg, a);
      break;
    case TapeOp::Div:
      if (kb && cb == 1) return a;
      break;
    case TapeOp::Neg:
      if (code_[value_instr(a)].op == TapeOp::Neg) return code_[value_instr(a)].in[0];
      break;
    case TapeOp::Min:
    case TapeOp::Max:
      if (a == b) return a;
      break;
    case TapeOp::Select:
      if (ka) return ca >= 0 ? b : c;
      if (b == c) return b;
      break;
    case TapeOp::Input:
    case TapeOp::Const:
    case TapeOp::Abs:
    case TapeOp::Sqrt:
    case TapeOp::Exp:
    case TapeOp::Log:
    case TapeOp::Sin:
    case TapeOp::Cos:
    case TapeOp::Acos:
    case TapeOp::Asin:
    case TapeOp::Tan:
    case TapeOp::Floor:
    case TapeOp::Atan2:
    case TapeOp::Mod:
    case TapeOp::Sign:
    case TapeOp::Mask:
    case TapeOp::Pow:
    case TapeOp::Leaf: break;  // no identities
  }
  if (commutative(op) && b < a) std::swap(a, b);
  SsaInstr ins{op};
  ins.in[0] = a;
  ins.in[1] = n >= 2 ? b : 0;
  ins.in[2] = n >= 3 ? c : 0;
  return emit({op, ins.in[0], ins.in[1], ins.in[2], 0, 0}, ins);
}

uint32_t SsaBuilder::multi(TapeOp op, const SsaValue p[3], uint32_t aux, int order, int nout) {
  const Key key{op, p[0], p[1], p[2], 0, aux};
  auto it = numbering_.find(key);
  if (it != numbering_.end()) {
    SsaInstr& ins = code_[it->second];
    if (order > ins.order) {
      ins.order = uint8_t(order);
      ins.nout = uint16_t(nout);
    }
    return it->second;
  }
  SsaInstr ins{op};
  ins.order = uint8_t(order);
  ins.nout = uint16_t(nout);
  for (int i = 0; i < 3; ++i) ins.in[i] = p[i];
  ins.aux = aux;
  numbering_.emplace(key, uint32_t(code_.size()));
  code_.push_back(ins);
  return uint32_t(code_.size() - 1);
}

}  // namespace felt
