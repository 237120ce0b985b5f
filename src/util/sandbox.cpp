// The sandbox's roots, process-wide and scoped.
#include "util/sandbox.h"

#include <mutex>
#include <system_error>
#include <utility>

#include "util/error.h"

namespace felt {

namespace fs = std::filesystem;

namespace {

std::mutex g_sandbox_mutex;
Sandbox g_sandbox;

fs::path existing_folder(const std::string& dir, const char* what) {
  std::error_code ec;
  const fs::path canonical = dir.empty() ? fs::path() : fs::canonical(dir, ec);
  if (dir.empty() || ec || !fs::is_directory(canonical))
    throw Error(std::string(what) + " '" + dir + "' is not an existing directory");
  return canonical;
}

// `inner` is `root` or below it (both absolute and canonical).
bool within(const fs::path& inner, const fs::path& root) {
  auto i = inner.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++i)
    if (i == inner.end() || *i != *r) return false;
  return true;
}

}  // namespace

SandboxScope::SandboxScope(const std::string& root, const std::vector<std::string>& readable) {
  Sandbox next;
  next.root = existing_folder(root, "the sandbox").string();
  for (const std::string& dir : readable) next.readable.push_back(existing_folder(dir, "the readable folder").string());
  std::lock_guard<std::mutex> lock(g_sandbox_mutex);
  previous_ = std::exchange(g_sandbox, std::move(next));
}

SandboxScope::~SandboxScope() {
  std::lock_guard<std::mutex> lock(g_sandbox_mutex);
  g_sandbox = std::move(previous_);
}

Sandbox current_sandbox() {
  std::lock_guard<std::mutex> lock(g_sandbox_mutex);
  return g_sandbox;
}

std::string sandbox_refuses_write(const fs::path& target) {
  const Sandbox s = current_sandbox();
  if (s.root.empty() || within(target, s.root)) return "";
  return "it is outside the sandbox '" + s.root + "'";
}

std::string sandbox_refuses_read(const std::string& path) {
  const Sandbox s = current_sandbox();
  if (s.root.empty()) return "";
  // Every link followed, as the read will; a path that does not exist is judged by
  // the part that does, so the answer says nothing of what lies outside.
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (!ec && within(real, s.root)) return "";
  for (const std::string& dir : s.readable)
    if (!ec && within(real, dir)) return "";
  return "it is outside the sandbox '" + s.root + "'";
}

}  // namespace felt
