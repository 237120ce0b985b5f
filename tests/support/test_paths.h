// Where the test programs find the checkout, the felt binary and their scratch space.
// The paths are compiled into one file, tests/support/test_paths.cpp: were they compile
// definitions of every test source, each object file would depend on where the checkout
// lies, and ccache could serve none of them to a clone in another folder.
#pragma once

namespace felt::test {
extern const char* const kSourceDir;     // the repository
extern const char* const kNotesDir;      // tests/notes: the scripts of the notes
extern const char* const kLangTestDir;   // tests/lang: golden scripts
extern const char* const kErrorTestDir;  // tests/errors: the error corpus
extern const char* const kTestTmpDir;    // tests/tmp in the build tree
extern const char* const kFeltBinary;    // the felt CLI
}  // namespace felt::test

#define FELT_SOURCE_DIR ::felt::test::kSourceDir
#define FELT_NOTES_DIR ::felt::test::kNotesDir
#define FELT_LANG_TEST_DIR ::felt::test::kLangTestDir
#define FELT_ERROR_TEST_DIR ::felt::test::kErrorTestDir
#define FELT_TEST_TMPDIR ::felt::test::kTestTmpDir
#define FELT_BINARY ::felt::test::kFeltBinary
