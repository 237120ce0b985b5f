// Script sources, positions in them, and the diagnostics sink every stage reports to.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace felt::lang {

struct SourceFile {
  std::string path;  // as the user named it (for messages)
  std::string text;
  std::vector<size_t> line_starts;  // offset of each line

  SourceFile(std::string p, std::string t);
  std::string line_text(int line) const;  // 1-based, without the newline
};

// A position: file, 1-based line and column. Travels in every token and AST node.
struct Loc {
  const SourceFile* file = nullptr;
  int line = 0;
  int col = 0;
};

enum class Severity { Error, Warning };

struct Diagnostic {
  Severity severity;
  Loc loc;
  std::string message;
};

// Collects diagnostics from every stage; never exits. Formats them as compilers do:
//   file:line:col: error: message
//     source line
//     ^
class Diagnostics {
 public:
  void error(const Loc& loc, std::string message);
  void warning(const Loc& loc, std::string message);
  bool has_errors() const { return errors_ > 0; }
  int error_count() const { return errors_; }
  const std::vector<Diagnostic>& all() const { return list_; }
  std::string format() const;
  static std::string format(const Diagnostic& d);

 private:
  std::vector<Diagnostic> list_;
  int errors_ = 0;
};

// A runtime error of a script: reported at the construct that failed.
struct ScriptError {
  Loc loc;
  std::string message;
};

}  // namespace felt::lang
