// A hash of text that is the same in every process and on every machine (std::hash
// promises neither): FNV-1a, 64 bits. For identities written into files.
#pragma once

#include <cstdint>
#include <string_view>

namespace felt {

constexpr uint64_t kTextHashStart = 14695981039346656037ull;

// `h` extended by `text` and a separator no text holds, so ("ab", "c") != ("a", "bc").
inline uint64_t text_hash(std::string_view text, uint64_t h = kTextHashStart) {
  for (const char c : text) h = (h ^ uint8_t(c)) * 1099511628211ull;
  return (h ^ 0x100) * 1099511628211ull;
}

}  // namespace felt
