// Shared by the libFuzzer targets: a private scratch directory for the files a target
// writes (inputs handed to readers by path; a sandboxed script's outputs), removed
// when the process exits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace felt::fuzz {

// The directory, created on first use (under $TMPDIR, /dev/shm where it exists).
const std::string& scratch_dir();

// Writes `size` bytes to scratch_dir()/name and returns the path.
std::string write_input(const std::string& name, const uint8_t* data, size_t size);

}  // namespace felt::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
