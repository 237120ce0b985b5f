// Decisions from bounds, and the rewrite of a tape's SSA that applies them.
#include "field/prune.h"

#include <atomic>
#include <cstdlib>
#include <cstring>

#include "field/register_alloc.h"
#include "field/ssa.h"

namespace felt {

// Each rule returns an operand only where the op's definition returns it at every point
// of the region. A bound's interval holds every non-NaN value; `nan` says NaN may occur.
Choice decide(TapeOp op, const Bound& a, const Bound& b) {
  switch (op) {
    case TapeOp::Min:
      // b < a ? b : a. With a <= b wherever both are numbers, b < a is false; it is also
      // false where either is NaN: always a, whatever NaN may do.
      if (a.v.hi <= b.v.lo) return Choice::First;
      // b < a wherever both are numbers; NaN would make it false, so neither may be.
      if (b.v.hi < a.v.lo && !a.nan && !b.nan) return Choice::Second;
      return Choice::Keep;
    case TapeOp::Max:  // b > a ? b : a, the mirror image
      if (b.v.hi <= a.v.lo) return Choice::First;
      if (b.v.lo > a.v.hi && !a.nan && !b.nan) return Choice::Second;
      return Choice::Keep;
    case TapeOp::Select:  // a >= 0 ? b : c; a NaN a chooses c
      if (a.v.lo >= 0 && !a.nan) return Choice::Second;
      if (a.v.hi < 0) return Choice::Third;
      return Choice::Keep;
    case TapeOp::Abs:
      // |a| is a itself only for a > 0 (|-0| = +0), and never NaN (|NaN| clears the sign).
      if (a.v.lo > 0 && !a.nan) return Choice::First;
      if (a.v.hi < 0 && !a.nan) return Choice::Negated;
      return Choice::Keep;
    case TapeOp::Sign:  // 1, -1, else 0 (NaN gives 0)
      if (a.v.lo > 0 && !a.nan) return Choice::One;
      if (a.v.hi < 0 && !a.nan) return Choice::MinusOne;
      if (a.v.lo == 0 && a.v.hi == 0) return Choice::Zero;  // +-0, or NaN: 0 either way
      return Choice::Keep;
    case TapeOp::Mask:  // a >= 0 ? 1 : 0 (NaN gives 0)
      if (a.v.lo >= 0 && !a.nan) return Choice::One;
      if (a.v.hi < 0) return Choice::Zero;
      return Choice::Keep;
    default: return Choice::Keep;
  }
}

namespace {

// What each instruction needs kept, given the choices: backward from the results, a
// live decided instruction passes its liveness to the operand it reduces to (or to
// none, for a constant), a live kept one to all its inputs. One sweep: it is the dead
// code pass, with the choices applied.
void live_under(const SsaProgram& p, const std::vector<Choice>& choices, std::vector<uint8_t>& live) {
  live.assign(p.code.size(), 0);
  for (SsaValue v : p.results) live[value_instr(v)] = 1;
  for (size_t k = p.code.size(); k-- > 0;) {
    if (!live[k]) continue;
    const SsaInstr& ins = p.code[k];
    switch (choices[k]) {
      case Choice::Keep:
        for (int j = 0; j < tape_op_inputs(ins.op); ++j) live[value_instr(ins.in[j])] = 1;
        break;
      case Choice::First:
      case Choice::Negated: live[value_instr(ins.in[0])] = 1; break;
      case Choice::Second: live[value_instr(ins.in[1])] = 1; break;
      case Choice::Third: live[value_instr(ins.in[2])] = 1; break;
      case Choice::Zero:
      case Choice::One:
      case Choice::MinusOne: break;
    }
  }
}

// The live instructions forward: decided ones become the value they reduce to (a Neg,
// a new Const, or an operand's value), kept ones are copied with their inputs renamed.
// No folding and no identities: every kept instruction computes what it computed.
SsaProgram rewrite(const SsaProgram& in, const std::vector<Choice>& choices) {
  // Scratch kept per thread: this runs once per region with a tape of its own.
  thread_local std::vector<uint8_t> live;
  thread_local std::vector<SsaValue> now;
  live_under(in, choices, live);
  size_t kept = 0;
  for (const uint8_t l : live) kept += l;
  SsaProgram out;
  out.code.reserve(kept);
  // A value of `in` as a value of `out`; a multi-output instruction's slots follow its
  // first, so renaming adds the slot.
  now.resize(in.code.size());
  auto renamed = [&](SsaValue v) { return now[value_instr(v)] + value_slot(v); };
  auto push = [&](const SsaInstr& i) {
    out.code.push_back(i);
    return make_value(uint32_t(out.code.size() - 1), 0);
  };
  auto constant = [&](float v) {
    SsaInstr c{TapeOp::Const};
    c.imm = v;
    return push(c);
  };
  for (size_t k = 0; k < in.code.size(); ++k) {
    if (!live[k]) continue;
    const SsaInstr& ins = in.code[k];
    switch (choices[k]) {
      case Choice::First: now[k] = renamed(ins.in[0]); break;
      case Choice::Second: now[k] = renamed(ins.in[1]); break;
      case Choice::Third: now[k] = renamed(ins.in[2]); break;
      case Choice::Zero: now[k] = constant(0.0f); break;
      case Choice::One: now[k] = constant(1.0f); break;
      case Choice::MinusOne: now[k] = constant(-1.0f); break;
      case Choice::Negated: {
        SsaInstr neg{TapeOp::Neg};
        neg.in[0] = renamed(ins.in[0]);
        now[k] = push(neg);
        break;
      }
      case Choice::Keep: {
        // Copied, then renamed in place (renaming a local copy and pushing it stalled on
        // store forwarding).
        now[k] = push(ins);
        SsaInstr& copy = out.code.back();
        for (int j = 0; j < tape_op_inputs(ins.op); ++j) copy.in[j] = renamed(ins.in[j]);
        break;
      }
    }
  }
  for (SsaValue v : in.results) out.results.push_back(renamed(v));
  return out;
}

}  // namespace

Tape prune(const Tape& tape, const std::vector<Choice>& choices) {
  SsaProgram ssa = rewrite(*tape.ssa, choices);
  Tape out;
  out.root_types = tape.root_types;
  out.leaves = tape.leaves;
  allocate_registers(ssa, out);
  out.ssa = std::make_shared<const SsaProgram>(std::move(ssa));
  return out;
}

namespace {
std::atomic<int> pruning{-1};  // -1: not yet read from the environment
}  // namespace

bool pruning_enabled() {
  if (pruning.load() < 0) {
    const char* env = std::getenv("FELT_PRUNE");
    pruning.store(env && std::strcmp(env, "0") == 0 ? 0 : 1);
  }
  return pruning.load() == 1;
}

void set_pruning_enabled(bool on) { pruning.store(on ? 1 : 0); }

const Tape* PrunedTapes::specialise(const Tape* from, const std::vector<Choice>& choices) {
  // Fewer decisions than one instruction in 64: not worth a tape of its own.
  size_t decided = 0;
  for (const Choice c : choices) decided += c != Choice::Keep;
  if (decided == 0 || decided * 64 < from->code.size()) return from;
  auto pruned = std::make_unique<Tape>(prune(*from, choices));
  if (pruned->code.size() * 10 >= from->code.size() * 9) return from;
  const std::lock_guard<std::mutex> lock(mutex_);
  tapes_.push_back(std::move(pruned));
  return tapes_.back().get();
}

size_t PrunedTapes::size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return tapes_.size();
}

}  // namespace felt
