// libFuzzer target: a mesh reader on arbitrary bytes, the one FELT_FUZZ_EXTENSION
// (".obj" or ".ply") picks. Refusals are felt::Error.
#include "fuzz_support.h"
#include "geom/mesh_io.h"
#include "util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = felt::fuzz::write_input(std::string("input") + FELT_FUZZ_EXTENSION, data, size);
  try {
    felt::read_mesh(path);
  } catch (const felt::Error&) {}
  return 0;
}
