// The one object file of each test program that knows where the checkout lies.
#include "test_paths.h"

namespace felt::test {
const char* const kSourceDir = FELT_PATH_SOURCE;
const char* const kNotesDir = FELT_PATH_SOURCE "/tests/notes";
const char* const kLangTestDir = FELT_PATH_SOURCE "/tests/lang";
const char* const kErrorTestDir = FELT_PATH_SOURCE "/tests/errors";
const char* const kTestTmpDir = FELT_PATH_TMP;
const char* const kFeltBinary = FELT_PATH_BINARY;
}  // namespace felt::test
