// Inputs are regular files: a directory, a device (/dev/zero, /dev/urandom) or a pipe
// given as a script, mesh or cache is refused with a reason, never read without end.
#pragma once

#include <cstdint>
#include <string>

namespace felt {

// Empty when `path` (links followed) is a regular file of at most `max_bytes` that the
// sandbox (util/sandbox.h) lets FELT read; else why it cannot be read: "there is no such
// file", "it is a directory", "it is outside the sandbox '...'", ...
std::string unreadable_reason(const std::string& path, uint64_t max_bytes = UINT64_MAX);

// Throws felt::Error("cannot read 'path': <reason>") unless `path` can be read.
void require_readable(const std::string& path, uint64_t max_bytes = UINT64_MAX);

}  // namespace felt
