// Where outputs go: the place a write really lands, and the check every writer makes.
#pragma once

#include <filesystem>
#include <string>

namespace felt {

// The file that writing `path` creates or replaces: symlinks in the last component
// followed (a dangling one too, as open(O_CREAT) would follow it), up to 40 of them,
// then the folder made canonical. Throws felt::Error naming `path` if the folder does
// not exist or the chain of links does not end.
std::filesystem::path output_target(const std::string& path);

// Throws felt::Error naming `path` and the reason unless a file can be written there:
// its folder exists and is writable, it is not a directory, and in a sandbox
// (util/sandbox.h) its output_target lies inside the root. Writers call it before their
// work, so a bad output path fails in a millisecond instead of after a long render.
// Returns the output_target it checked.
std::filesystem::path check_output_path(const std::string& path);

}  // namespace felt
