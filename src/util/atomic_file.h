// Atomic file output: write to a temporary sibling, then rename over the target.
#pragma once

#include <functional>
#include <string>

namespace felt {

// Calls `write(temp_path)` and renames the result to `path` only if it returns normally;
// on any exception the temporary is removed and the exception propagates, so a failed
// run never leaves a half-written file (nor clobbers an existing good one). Replacing
// keeps the old file's permissions; a symlink is written through (its target is
// replaced, the link stays a link).
void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

}  // namespace felt
