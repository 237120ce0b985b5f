// Checks of input paths before they are opened.
#include "util/input_file.h"

#include <filesystem>
#include <system_error>

#include "util/error.h"
#include "util/sandbox.h"

namespace felt {

std::string unreadable_reason(const std::string& path, uint64_t max_bytes) {
  namespace fs = std::filesystem;
  if (const std::string why = sandbox_refuses_read(path); !why.empty()) return why;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) return "there is no such file";
  if (ec) return ec.message();
  if (st.type() == fs::file_type::directory) return "it is a directory";
  if (st.type() != fs::file_type::regular) return "it is not a regular file (a device, pipe or socket)";
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) return ec.message();
  if (size > max_bytes)
    return "it is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) + " allowed";
  return "";
}

void require_readable(const std::string& path, uint64_t max_bytes) {
  const std::string why = unreadable_reason(path, max_bytes);
  if (!why.empty()) throw Error("cannot read '" + path + "': " + why);
}

}  // namespace felt
