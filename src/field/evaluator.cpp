// Which evaluators run tapes: the tape interpreters, or the compiled backend
// (field/compiled.h) where FELT_BACKEND=compiled forces it or, by default, where a
// consumer's work is large enough to repay compiling; the interpreter wherever no
// compiler works.
#include "field/evaluator.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "field/compiled.h"
#include "field/eval_batch.h"
#include "field/eval_interval.h"

namespace felt {

namespace {

std::atomic<int> chosen{-1};  // a Backend, or -1: not yet read from the environment

// Where compiling pays (evaluator.h): long, arithmetic-heavy, over many points.
bool compiling_pays(const Tape& tape, double points) {
  size_t leaves = 0;
  for (const Instr& i : tape.code) leaves += i.op == TapeOp::Leaf;
  const double n = double(tape.code.size());
  return n >= 500 && double(leaves) * 16 < n && points * n >= 2e9;
}

std::unique_ptr<PointEvaluator> make(const Tape& tape, bool compiled) {
  if (compiled) {
    std::string why;
    if (auto kernel = compile_kernel(tape, &why)) return make_compiled_evaluator(tape, std::move(kernel));
    static std::once_flag warned;
    std::call_once(warned, [&] {
      std::fprintf(stderr, "felt: the compiled backend: %s; the interpreter evaluates instead\n", why.c_str());
    });
  }
  return std::make_unique<BatchEvaluator>(tape);
}

}  // namespace

Backend backend() {
  int b = chosen.load();
  if (b < 0) {
    const char* env = std::getenv("FELT_BACKEND");
    b = int(env && std::strcmp(env, "compiled") == 0 ? Backend::Compiled
            : env && std::strcmp(env, "interp") == 0 ? Backend::Interp
                                                     : Backend::Auto);
    chosen.store(b);
  }
  return Backend(b);
}

void set_backend(Backend b) { chosen.store(int(b)); }

std::unique_ptr<PointEvaluator> make_point_evaluator(const Tape& tape) {
  return make(tape, backend() == Backend::Compiled);
}

std::unique_ptr<PointEvaluator> make_point_evaluator(const Tape& tape, double points) {
  const Backend b = backend();
  return make(tape, b == Backend::Compiled || (b == Backend::Auto && compiling_pays(tape, points)));
}

std::unique_ptr<BoxEvaluator> make_box_evaluator(const Tape& tape) { return std::make_unique<IntervalEvaluator>(tape); }

}  // namespace felt
