// Source files and diagnostic formatting.
#include "lang/source.h"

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
    const std::string src = d.loc.file->line_text(d.loc.line);
    out += "  " + src + "\n  ";
    for (int i = 1; i < d.loc.col && size_t(i - 1) < src.size(); ++i) out += src[size_t(i - 1)] == '\t' ? '\t' : ' ';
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
