// Which evaluators run tapes: the tape interpreters, or with FELT_BACKEND=compiled the
// compiled backend (field/compiled.h), falling back to the interpreter where it cannot
// compile.
#include "field/evaluator.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "field/compiled.h"
#include "field/eval_batch.h"
#include "field/eval_interval.h"

namespace felt {

namespace {

bool compiled_backend() {
  static const bool on = [] {
    const char* env = std::getenv("FELT_BACKEND");
    return env && std::strcmp(env, "compiled") == 0;
  }();
  return on;
}

}  // namespace

std::unique_ptr<PointEvaluator> make_point_evaluator(const Tape& tape) {
  if (compiled_backend()) {
    std::string why;
    if (auto kernel = compile_kernel(tape, &why)) return make_compiled_evaluator(tape, std::move(kernel));
    static std::once_flag warned;
    std::call_once(warned, [&] {
      std::fprintf(stderr, "felt: FELT_BACKEND=compiled: %s; the interpreter evaluates instead\n", why.c_str());
    });
  }
  return std::make_unique<BatchEvaluator>(tape);
}

std::unique_ptr<BoxEvaluator> make_box_evaluator(const Tape& tape) { return std::make_unique<IntervalEvaluator>(tape); }

}  // namespace felt
