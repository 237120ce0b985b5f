# Writes OUT, a C++ source defining `const char* FUNCTION()` that returns the text of IN.
file(READ ${IN} text)
file(WRITE ${OUT}.tmp "// Generated from ${IN} by cmake/embed_file.cmake; do not edit.
namespace felt {
const char* ${FUNCTION}() {
  return R\"felt_source(${text})felt_source\";
}
}  // namespace felt
")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
