// libFuzzer target: the whole script path (lex, parse, check, run) in the sandbox, with
// a small memory limit, a step budget and 8x8 images. Any error is fine; a crash, an
// escaped exception, a sanitizer report or a hang is a finding.
#include <cstdlib>
#include <sstream>

#include "fuzz_support.h"
#include "lang/driver.h"
#include "util/memory_limit.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool once = [] {
    // Set in the environment too, so the sandbox keeps it instead of its 1 GiB default.
    setenv("FELT_MEMORY_LIMIT", "256M", 1);
    felt::set_memory_limit_bytes(uint64_t(256) << 20);
    return true;
  }();
  (void)once;
  felt::lang::ScriptOptions options;
  options.sandbox = felt::fuzz::scratch_dir();
  options.max_steps = 100000;
  options.render.width = options.render.height = 8;
  options.render.output = felt::fuzz::scratch_dir() + "/out.exr";
  std::ostringstream out, err;
  felt::lang::run_script_text("fuzz.felt", std::string(reinterpret_cast<const char*>(data), size), options, out, err);
  return 0;
}
