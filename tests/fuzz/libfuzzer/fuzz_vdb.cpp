// libFuzzer target: readcache's path (the structural check, then OpenVDB under the
// allocation budget) on arbitrary bytes. Refusals are felt::Error.
#include "fuzz_support.h"
#include "grid/vdb_io.h"
#include "util/error.h"
#include "util/memory_limit.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool once = [] {
    felt::set_memory_limit_bytes(uint64_t(512) << 20);
    return true;
  }();
  (void)once;
  const std::string path = felt::fuzz::write_input("input.vdb", data, size);
  try {
    felt::read_vdb(path, "");
  } catch (const felt::Error&) {}
  return 0;
}
