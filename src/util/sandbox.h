// The sandbox of untrusted scripts (felt run --sandbox DIR, felt.run(..., sandbox=DIR)):
// what they may write, what they may read, and how long they may run.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace felt {

struct Sandbox {
  std::string root;                   // canonical; every file written lands inside it
  std::vector<std::string> readable;  // canonical; files read lie inside root or one of these
};

// Confines the process's file access to `root` (writes) and `root` plus `readable`
// (reads) while it lives, then restores what was in force before. Paths are compared
// once symlinks and ".." are resolved; FELT's standard library is built in and needs no
// reading. Throws felt::Error unless every folder is an existing directory ("" is not one).
class SandboxScope {
 public:
  explicit SandboxScope(const std::string& root, const std::vector<std::string>& readable = {});
  ~SandboxScope();
  SandboxScope(const SandboxScope&) = delete;
  SandboxScope& operator=(const SandboxScope&) = delete;

 private:
  Sandbox previous_;
};

Sandbox current_sandbox();  // root "" when none is in force

// Why the sandbox refuses to let FELT write the file whose resolved place is `target`
// (a canonical folder and a name: util/output_path.h output_target), or read `path`;
// "" when it allows it or there is no sandbox.
std::string sandbox_refuses_write(const std::filesystem::path& target);
std::string sandbox_refuses_read(const std::string& path);

}  // namespace felt
