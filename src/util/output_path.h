// Where outputs may go: the write check every writer makes, and the sandbox root.
#pragma once

#include <string>

namespace felt {

// Confines every file FELT writes to the directory `dir` (felt run --sandbox DIR); ""
// lifts the confinement. Throws felt::Error if `dir` is not an existing directory.
void confine_writes_to(const std::string& dir);
const std::string& write_root();  // "" when writes are not confined

// Throws felt::Error naming `path` and the reason unless a file can be written there:
// its folder exists and is writable, it is not a directory, and (in a sandbox) it lies
// inside the root once symlinks and ".." are resolved. Writers call it before their
// work, so a bad output path fails in a millisecond instead of after a long render.
void check_output_path(const std::string& path);

}  // namespace felt
