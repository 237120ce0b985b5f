// Scratch files for the fuzz targets.
#include "fuzz_support.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace felt::fuzz {

namespace {

std::string make_scratch() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const char* tmp = std::getenv("TMPDIR");
  const fs::path base = tmp                                ? fs::path(tmp)
                        : fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm")
                                                           : fs::temp_directory_path();
  std::string templ = (base / "felt-fuzz-XXXXXX").string();
  if (!::mkdtemp(templ.data())) std::abort();
  static const std::string dir = templ;
  std::atexit([] {
    std::error_code e;
    std::filesystem::remove_all(dir, e);
  });
  return templ;
}

}  // namespace

const std::string& scratch_dir() {
  static const std::string dir = make_scratch();
  return dir;
}

std::string write_input(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

}  // namespace felt::fuzz
