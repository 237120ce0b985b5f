// The script pipeline: read, parse, check, run; errors formatted once.
#include "lang/driver.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include "lang/builtins.h"
#include "lang/checker.h"
#include "lang/interpreter.h"
#include "lang/parser.h"
#include "lang/stdlib.h"
#include "util/cancel.h"
#include "util/error.h"
#include "util/input_file.h"
#include "util/memory_limit.h"
#include "util/sandbox.h"
#include "util/text_hash.h"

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

// A usage error (no script position): to options.failure when the caller reports
// errors itself, else to `err`; exit status 2.
int usage_error(const ScriptOptions& options, std::ostream& err, const std::string& message) {
  if (options.failure) *options.failure = {std::string(), 0, 0, message, "felt: error: " + message + "\n"};
  else err << "felt: error: " << message << "\n";
  return 2;
}

// What decides a render's pixels from outside the script: its text, the params set and
// the render overrides but the strip (RenderOverrides::job).
uint64_t job_identity(const std::string& text, const ScriptOptions& o) {
  uint64_t h = text_hash(text);
  for (const auto& [name, value] : o.overrides) h = text_hash(value, text_hash(name, h));
  for (const auto& [name, value] : o.param_values) h = text_hash(name, h);
  const RenderOverrides& r = o.render;
  return text_hash(std::to_string(r.width) + "x" + std::to_string(r.height) + " " + std::to_string(r.step) + " " +
                       std::to_string(r.frame) + " " + r.output + " " + r.suffix,
                   h);
}

// A param given by a host takes the first of its readings (the value, then its
// alternatives) that converts to the param's declared type, arrays element by element;
// the checker reports a value that fits none, as its first reading.
void choose_param_readings(const Script& prog, const std::map<std::string, std::vector<TypedValue>>& alternatives,
                           std::map<std::string, TypedValue>& values) {
  for (const StmtPtr& s : prog.statements) {
    if (s->k != Stmt::K::VarDecl || !s->decl->param) continue;
    const auto given = values.find(s->decl->name);
    if (given == values.end() || conversion_cost(given->second.type, s->decl->type) >= 0) continue;
    std::vector<TypedValue> readings = {given->second};
    if (const auto alt = alternatives.find(s->decl->name); alt != alternatives.end())
      readings.insert(readings.end(), alt->second.begin(), alt->second.end());
    const Type& declared = s->decl->type;
    for (const TypedValue& reading : readings)
      if (host_conversion_cost(reading.type, declared) >= 0) {
        given->second = {convert_host(reading.value, reading.type, declared), declared};
        break;
      }
  }
}

}  // namespace

int run_script_text(const std::string& path, const std::string& text, const ScriptOptions& options, std::ostream& out,
                    std::ostream& err) {
  if (text.size() > kMostScriptBytes)  // as for a script file (read_file)
    return usage_error(options, err,
                       "the script '" + path + "' is " + std::to_string(text.size()) + " bytes, more than the " +
                           std::to_string(kMostScriptBytes) + " allowed");
  // The sandbox is in force from the first include to the last write; the limits it
  // brings last as long (the memory limit is restored after the run).
  const bool sandboxed = !options.sandbox.empty() || !options.readable.empty();
  const MemoryLimitScope memory(kSandboxMemory, sandboxed && !memory_limit_from_environment());
  std::optional<SandboxScope> sandbox;
  RunOptions ro;
  ro.max_steps = options.max_steps;
  double seconds = options.time_limit;
  if (sandboxed) {
    try {
      sandbox.emplace(options.sandbox, options.readable);
    } catch (const Error& e) { return usage_error(options, err, e.what()); }
    if (!ro.max_steps) ro.max_steps = kSandboxSteps;
    if (seconds <= 0) seconds = kSandboxSeconds;
  }
  const CancelScope budget(seconds);
  Diagnostics diags;
  Script prog = parse_script(path, text, diags, read_file);
  for (const auto& [name, hv] : options.host_values) {
    auto d = std::make_unique<VarDecl>();
    d->name = name;
    d->type = hv.type;
    prog.host_globals.push_back(std::move(d));
  }
  std::map<std::string, TypedValue> param_values = options.param_values;
  choose_param_readings(prog, options.param_alternatives, param_values);
  std::map<std::string, Type> param_types;
  for (const auto& [name, pv] : param_values) param_types[name] = pv.type;
  if (!diags.has_errors())
    check_script(prog, diags, options.overrides, param_types, options.variables || options.last_value);
  // Errors go to `err`, or to options.failure when the caller reports them itself.
  auto report = [&](const Loc& loc, const std::string& message, const std::string& formatted) {
    if (!options.failure) {
      err << formatted;
      return;
    }
    if (options.failure->message.empty())
      *options.failure = {loc.file ? loc.file->path : std::string(), loc.line, loc.col, message, std::string()};
    options.failure->text += formatted;
  };
  if (diags.has_errors()) {
    // Errors first: warnings (unused variables and the like) wait until they are fixed.
    for (const Diagnostic& d : diags.all())
      if (d.severity == Severity::Error) report(d.loc, d.message, Diagnostics::format(d));
    bool usage_only = true;
    for (const Diagnostic& d : diags.all())
      if (d.severity == Severity::Error && d.loc.file) usage_only = false;
    return usage_only ? 2 : 1;
  }
  err << diags.format();
  if (options.check_only) return 0;
  ro.out = &out;
  ro.err = &err;
  ro.overrides = options.overrides;
  ro.render = options.render;
  ro.render.job = job_identity(text, options);
  ro.param_values = std::move(param_values);
  ro.host_values = options.host_values;
  ro.variables = options.variables;
  ro.last_value = options.last_value;
  try {
    interpret(prog, ro);
  } catch (const ScriptError& e) {
    out.flush();
    report(e.loc, e.message, Diagnostics::format({Severity::Error, e.loc, e.message}));
    return 1;
  } catch (const Error& e) {
    out.flush();
    report(Loc{}, e.what(), std::string("felt: error: ") + e.what() + "\n");
    return 1;
  } catch (const std::bad_alloc&) {
    out.flush();
    report(Loc{}, "out of memory", "felt: error: out of memory\n");
    return 1;
  }
  return 0;
}

int run_script(const std::string& path, const ScriptOptions& options, std::ostream& out, std::ostream& err) {
  const auto text = read_file(path);
  if (!text) {
    const std::string why = unreadable_reason(path, kMostScriptBytes);
    return usage_error(options, err, "cannot read script '" + path + "'" + (why.empty() ? "" : ": " + why));
  }
  return run_script_text(path, *text, options, out, err);
}

const std::vector<LibraryFunction>& library_functions() {
  static const std::vector<LibraryFunction> all = [] {
    std::vector<LibraryFunction> found;
    for (const auto& [file, source] : stdlib_files()) {
      std::istringstream lines(source);
      std::string line, comment;
      while (std::getline(lines, line)) {
        if (line.rfind("//", 0) == 0) {
          const size_t text = std::min(line.size(), line.find_first_not_of("/ "));
          comment += (comment.empty() ? "" : "\n") + line.substr(text);
        } else if (line.rfind("func ", 0) == 0) {
          std::string sig = line.substr(5);
          while (sig.find(')') == std::string::npos && std::getline(lines, line)) sig += " " + line;
          sig = sig.substr(0, sig.find(')') + 1);
          std::string clean;  // collapse runs of whitespace
          for (char c : sig)
            if (!(std::isspace(static_cast<unsigned char>(c)) &&
                  (clean.empty() || clean.back() == ' ' || clean.back() == '(')))
              clean += std::isspace(static_cast<unsigned char>(c)) ? ' ' : c;
          while (clean.find(" )") != std::string::npos) clean.erase(clean.find(" )"), 1);
          const size_t paren = clean.find('('), space = clean.rfind(' ', paren);
          found.push_back({clean.substr(space + 1, paren - space - 1), clean, comment, file});
          comment.clear();
        } else {
          comment.clear();
        }
      }
    }
    return found;
  }();
  return all;
}

const Builtin* library_overloads(const std::string& name) {
  static const std::map<std::string, Builtin> all = [] {
    Diagnostics diags;
    const Script library =
        parse_script("<library>", "", diags, [](const std::string&) { return std::optional<std::string>(); });
    std::map<std::string, Builtin> found;
    for (const auto& f : library.funcs) {
      Builtin& b = found[f->name];
      b.name = f->name;
      Overload& o = b.overloads.emplace_back();
      o.result = f->result;
      for (const VarDecl& p : f->params) o.params.push_back(param(p.name, p.type));
    }
    return found;
  }();
  const auto it = all.find(name);
  return it == all.end() ? nullptr : &it->second;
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
    for (const LibraryFunction& f : library_functions()) {
      const std::string first = f.comment.substr(0, f.comment.find('\n'));
      out << "  " << f.signature << (first.empty() ? "" : "\n      " + first) << "\n";
    }
    return true;
  }
  if (const Builtin* b = reg.find(name)) {
    out << name << ": " << b->doc << "\n";
    for (const Overload& o : b->overloads) out << "  " << o.signature(name) << "\n";
    if (!b->details.empty()) out << "\n" << b->details << "\n";
    return true;
  }
  bool any = false;  // a library function: each overload with its comment
  for (const LibraryFunction& f : library_functions())
    if (f.name == name) {
      out << (any ? "\n" : "") << f.signature << "    (lib/felt/" << f.file << ")\n";
      std::istringstream comment(f.comment);
      for (std::string line; std::getline(comment, line);) out << "  " << line << "\n";
      any = true;
    }
  return any;
}

}  // namespace felt::lang
