// libFuzzer target: the .ply reader on arbitrary bytes. Refusals are felt::Error.
#include "fuzz_support.h"
#include "geom/mesh_io.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = felt::fuzz::write_input("input.ply", data, size);
  try {
    felt::read_mesh(path);
  } catch (const felt::Error&) {
  }
  return 0;
}
