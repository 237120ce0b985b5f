// Source files and diagnostic formatting.
#include "lang/source.h"

#include <algorithm>

namespace felt::lang {

SourceFile::SourceFile(std::string p, std::string t) : path(std::move(p)), text(std::move(t)) {
  line_starts.push_back(0);
  for (size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_starts.push_back(i + 1);
}

std::string SourceFile::line_text(int line) const {
  if (line < 1 || size_t(line) > line_starts.size()) return "";
  const size_t b = line_starts[size_t(line - 1)];
  size_t e = b;
  while (e < text.size() && text[e] != '\n' && text[e] != '\r') ++e;
  return text.substr(b, e - b);
}

void Diagnostics::error(const Loc& loc, std::string message) {
  list_.push_back({Severity::Error, loc, std::move(message)});
  ++errors_;
}

void Diagnostics::warning(const Loc& loc, std::string message) {
  list_.push_back({Severity::Warning, loc, std::move(message)});
}

std::string Diagnostics::format(const Diagnostic& d) {
  std::string out;
  if (d.loc.file) {
    out += d.loc.file->path + ":" + std::to_string(d.loc.line) + ":" + std::to_string(d.loc.col) + ": ";
  } else {
    out += "felt: ";
  }
  out += d.severity == Severity::Error ? "error: " : "warning: ";
  out += d.message + "\n";
  if (d.loc.file && d.loc.line > 0) {
    // A long line (a generated script) is shown as a window around the column.
    constexpr size_t kWidth = 120;
    const std::string line = d.loc.file->line_text(d.loc.line);
    const size_t col = size_t(std::max(d.loc.col, 1) - 1);
    size_t begin = 0, end = line.size();
    if (line.size() > kWidth) {
      begin = col > kWidth / 2 ? std::min(col - kWidth / 2, line.size() - kWidth) : 0;
      end = begin + kWidth;
    }
    const std::string before = begin > 0 ? "..." : "", after = end < line.size() ? "..." : "";
    const std::string src = before + line.substr(begin, end - begin) + after;
    const size_t caret = std::min(before.size() + col - std::min(col, begin), src.size());
    out += "  " + src + "\n  ";
    for (size_t i = 0; i < caret; ++i) out += src[i] == '\t' ? '\t' : ' ';
    out += "^\n";
  }
  return out;
}

std::string Diagnostics::format() const {
  std::string out;
  for (const Diagnostic& d : list_) out += format(d);
  return out;
}

}  // namespace felt::lang
