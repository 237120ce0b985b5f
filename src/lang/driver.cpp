// The script pipeline: read, parse, check, run; errors formatted once.
#include "lang/driver.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "lang/builtins.h"
#include "lang/checker.h"
#include "lang/interpreter.h"
#include "lang/parser.h"
#include "lang/stdlib.h"
#include "util/error.h"
#include "util/input_file.h"
#include "util/memory_limit.h"
#include "util/output_path.h"

namespace felt::lang {

namespace {

// Scripts and includes: regular files of at most 64 MiB.
constexpr uint64_t kMostScriptBytes = uint64_t(64) << 20;

std::optional<std::string> read_file(const std::string& path) {
  if (!unreadable_reason(path, kMostScriptBytes).empty()) return std::nullopt;
  std::ifstream f(path, std::ios::binary);
  if (!f) return std::nullopt;
  std::ostringstream s;
  s << f.rdbuf();
  if (f.bad()) return std::nullopt;
  return s.str();
}

}  // namespace

int run_script_text(const std::string& path, const std::string& text, const ScriptOptions& options,
                    std::ostream& out, std::ostream& err) {
  Diagnostics diags;
  Script prog = parse_script(path, text, diags, read_file);
  if (!diags.has_errors()) check_script(prog, diags, options.overrides);
  if (diags.has_errors()) {
    // Errors first: warnings (unused variables and the like) wait until they are fixed.
    for (const Diagnostic& d : diags.all())
      if (d.severity == Severity::Error) err << Diagnostics::format(d);
    bool usage_only = true;
    for (const Diagnostic& d : diags.all())
      if (d.severity == Severity::Error && d.loc.file) usage_only = false;
    return usage_only ? 2 : 1;
  }
  err << diags.format();
  if (options.check_only) return 0;
  RunOptions ro;
  ro.max_steps = options.max_steps;
  if (!options.sandbox.empty()) {
    try {
      confine_writes_to(options.sandbox);
    } catch (const Error& e) {
      err << "felt: error: " << e.what() << "\n";
      return 2;
    }
    if (!ro.max_steps) ro.max_steps = kSandboxSteps;
    if (!std::getenv("FELT_MEMORY_LIMIT")) set_memory_limit_bytes(kSandboxMemory);
  }
  ro.out = &out;
  ro.err = &err;
  ro.overrides = options.overrides;
  ro.render = options.render;
  try {
    interpret(prog, ro);
  } catch (const ScriptError& e) {
    out.flush();
    err << Diagnostics::format({Severity::Error, e.loc, e.message});
    return 1;
  } catch (const Error& e) {
    out.flush();
    err << "felt: error: " << e.what() << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    out.flush();
    err << "felt: error: out of memory\n";
    return 1;
  }
  return 0;
}

int run_script(const std::string& path, const ScriptOptions& options, std::ostream& out, std::ostream& err) {
  const auto text = read_file(path);
  if (!text) {
    const std::string why = unreadable_reason(path, kMostScriptBytes);
    err << "felt: error: cannot read script '" << path << "'" << (why.empty() ? "" : ": " + why) << "\n";
    return 2;
  }
  return run_script_text(path, *text, options, out, err);
}

bool print_help(const std::string& name, std::ostream& out) {
  const Registry& reg = builtins();
  if (name.empty()) {
    out << "Builtins (felt help NAME for details):\n";
    for (const auto& [n, b] : reg.all()) {
      std::string pad(n.size() < 16 ? 16 - n.size() : 1, ' ');
      out << "  " << n << pad << b.doc << "\n";
    }
    out << "\nStandard library (written in FELT):\n";
    // Each library function with the first line of the comment above it.
    for (const auto& [file, source] : stdlib_files()) {
      std::istringstream lines(source);
      std::string line, comment;
      while (std::getline(lines, line)) {
        if (line.rfind("//", 0) == 0) {
          if (comment.empty()) comment = line.substr(std::min(line.size(), line.find_first_not_of("/ ")));
        } else if (line.rfind("func ", 0) == 0) {
          std::string sig = line.substr(5);
          while (sig.find(')') == std::string::npos && std::getline(lines, line)) sig += " " + line;
          sig = sig.substr(0, sig.find(')') + 1);
          std::string clean;  // collapse runs of whitespace
          for (char c : sig)
            if (!(std::isspace(static_cast<unsigned char>(c)) && (clean.empty() || clean.back() == ' ' || clean.back() == '(')))
              clean += std::isspace(static_cast<unsigned char>(c)) ? ' ' : c;
          out << "  " << clean << (comment.empty() ? "" : "\n      " + comment) << "\n";
          comment.clear();
        } else {
          comment.clear();
        }
      }
      (void)file;
    }
    return true;
  }
  const Builtin* b = reg.find(name);
  if (!b) return false;
  out << name << ": " << b->doc << "\n";
  for (const Overload& o : b->overloads) out << "  " << o.signature(name) << "\n";
  if (!b->details.empty()) out << "\n" << b->details << "\n";
  return true;
}

}  // namespace felt::lang
