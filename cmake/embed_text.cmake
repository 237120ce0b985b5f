# Writes OUT, a C++ source defining `const char* NAME()` that returns the text of IN (the
# compiled backend compiles field/scalar_ops.h into every kernel, from this copy, so the
# installed binary needs no headers and kernels use the very arithmetic the interpreter does).
file(READ ${IN} text)
file(WRITE ${OUT}.tmp "// Generated from ${IN} by cmake/embed_text.cmake; do not edit.
namespace felt {
const char* ${NAME}() {
  return R\"felt_text(${text})felt_text\";
}
}  // namespace felt
")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
