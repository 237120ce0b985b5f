// The compiler driver: the passes from field graphs to a tape, in order, each one
// printable after it runs (FELT_DUMP=graph,derivatives,ssa,dce,tape or all).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "field/dead_code.h"
#include "field/derivative.h"
#include "field/lower.h"
#include "field/print.h"
#include "field/register_alloc.h"
#include "field/tape.h"
#include "util/error.h"
#include "util/large_stack.h"

namespace felt {

namespace {

bool dump_requested(const char* stage) {
  const char* env = std::getenv("FELT_DUMP");
  return env && (std::strstr(env, stage) || std::strstr(env, "all"));
}

void dump(const char* stage, const std::string& text) {
  if (dump_requested(stage)) std::fprintf(stderr, "== %s\n%s", stage, text.c_str());
}

}  // namespace

Tape compile(const std::vector<Field>& roots) {
  Tape tape;
  for (const Field& r : roots) {
    if (!r.valid()) throw Error("cannot evaluate an undefined field");
    tape.root_types.push_back(r.type());
  }
  uint32_t depth = 0;
  for (const Field& r : roots) depth = std::max(depth, r.node()->depth());
  constexpr uint32_t kMaxDepth = 200000;
  if (depth > kMaxDepth)
    throw Error("field expression is nested " + std::to_string(depth) + " levels deep (limit " +
                std::to_string(kMaxDepth) + "); cache an intermediate result with cachewrite");

  auto passes = [&] {
    if (dump_requested("graph")) dump("graph", dump_graph(roots));
    const std::vector<Field> expanded = expand_derivatives(roots);
    if (dump_requested("derivatives")) dump("derivatives", dump_graph(expanded));
    SsaProgram ssa = lower_to_ssa(expanded, tape.leaves);
    if (dump_requested("ssa")) dump("ssa", dump_ssa(ssa));
    eliminate_dead_code(ssa);
    if (dump_requested("dce")) dump("dce", dump_ssa(ssa));
    allocate_registers(ssa, tape);
    tape.ssa = std::make_shared<const SsaProgram>(std::move(ssa));
    if (dump_requested("tape")) dump("tape", tape.dump());
  };
  // Each nesting level costs up to a few KiB of stack in the recursive passes (more
  // under sanitizers); the reservation is virtual, touched only as deep as needed.
  if (depth > 256) {
    run_with_stack(size_t(depth) * 16384 + (64u << 20), passes);
  } else {
    passes();
  }
  return tape;
}

}  // namespace felt
