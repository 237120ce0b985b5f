// User-facing errors (bad input, absurd parameters) versus internal invariant failures.
#pragma once

#include <stdexcept>
#include <string>

namespace felt {

// Thrown for anything the user can fix: a type mismatch, a missing file, a domain too
// large for memory. The message is complete and meant to be printed as is.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// An internal bug: never the user's fault. Aborts with the location.
[[noreturn]] void internal_error(const char* file, int line, const char* condition);

}  // namespace felt

#define FELT_ASSERT(cond) ((cond) ? static_cast<void>(0) : ::felt::internal_error(__FILE__, __LINE__, #cond))
