# Writes OUT, a C++ source holding every lib/felt/*.felt file (the FELT standard library)
# so the felt binary needs no installed data files.
file(GLOB files RELATIVE ${LIB_DIR} ${LIB_DIR}/*.felt)
list(SORT files)
set(body "")
foreach(f ${files})
  file(READ ${LIB_DIR}/${f} text)
  string(APPEND body "    {\"${f}\", R\"felt_source(${text})felt_source\"},\n")
endforeach()
file(WRITE ${OUT}.tmp "// Generated from lib/felt by cmake/embed_stdlib.cmake; do not edit.
#include \"lang/stdlib.h\"

namespace felt::lang {

const std::vector<std::pair<std::string, std::string>>& stdlib_files() {
  static const std::vector<std::pair<std::string, std::string>> files = {
${body}  };
  return files;
}

const std::string* stdlib_source(const std::string& name) {
  for (const auto& [n, text] : stdlib_files())
    if (n == name) return &text;
  return nullptr;
}

}  // namespace felt::lang
")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
