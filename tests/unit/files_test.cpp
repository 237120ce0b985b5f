// Inputs must be regular files (no directory, device or pipe is read as a script, mesh
// or cache); outputs replace files atomically, keeping their permissions, and write
// through symlinks.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "geom/mesh_io.h"
#include "grid/vdb_io.h"
#include "lang/driver.h"
#include "test_util.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/input_file.h"

namespace felt {
namespace {

namespace fs = std::filesystem;

using Files = test::ScratchTest;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) { return e.what(); }
  return "";
}

TEST_F(Files, DirectoriesAndDevicesAreRefusedWithAReason) {
  EXPECT_EQ(unreadable_reason(dir_.string()), "it is a directory");
  EXPECT_EQ(unreadable_reason("/dev/zero"), "it is not a regular file (a device, pipe or socket)");
  EXPECT_EQ(unreadable_reason(at("none")), "there is no such file");
  fs::create_symlink("/dev/zero", at("zero.obj"));  // a link is followed to what it names
  EXPECT_EQ(error_of([&] { read_mesh(at("zero.obj")); }),
            "cannot read '" + at("zero.obj") + "': it is not a regular file (a device, pipe or socket)");
  fs::create_directory(at("dir.vdb"));
  EXPECT_EQ(error_of([&] { read_vdb(at("dir.vdb"), ""); }), "cannot read '" + at("dir.vdb") + "': it is a directory");
  std::ofstream(at("big.felt")) << "print(1);\n";
  EXPECT_NE(unreadable_reason(at("big.felt"), 4).find("more than the 4 allowed"), std::string::npos);
  EXPECT_EQ(unreadable_reason(at("big.felt")), "");
}

TEST_F(Files, ADirectoryOrDeviceAsAScriptIsAUsageError) {
  std::ostringstream out, err;
  EXPECT_EQ(lang::run_script(dir_.string(), {}, out, err), 2);
  EXPECT_EQ(err.str(), "felt: error: cannot read script '" + dir_.string() + "': it is a directory\n");
  std::ostringstream out2, err2;
  EXPECT_EQ(lang::run_script("/dev/urandom", {}, out2, err2), 2);
  EXPECT_NE(err2.str().find("it is not a regular file"), std::string::npos);
}

TEST_F(Files, ReplacingKeepsPermissionsAndWritesThroughLinks) {
  const std::string file = at("image.txt");
  std::ofstream(file) << "old";
  ASSERT_EQ(::chmod(file.c_str(), 0600), 0);
  write_atomically(file, [](const std::string& temp) { std::ofstream(temp) << "new"; });
  struct stat st;
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  std::stringstream text;
  text << std::ifstream(file).rdbuf();
  EXPECT_EQ(text.str(), "new");

  fs::create_symlink("image.txt", at("link.txt"));
  write_atomically(at("link.txt"), [](const std::string& temp) { std::ofstream(temp) << "through"; });
  EXPECT_TRUE(fs::is_symlink(at("link.txt")));
  std::stringstream through;
  through << std::ifstream(file).rdbuf();
  EXPECT_EQ(through.str(), "through");
  ASSERT_EQ(::stat(file.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  // Nothing but the two names is left behind.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++entries;
  EXPECT_EQ(entries, 2);
}

}  // namespace
}  // namespace felt

namespace felt {
namespace {

// A signal in the middle of a write removes the temporary (and leaves an older file
// intact); the process still ends by the signal.
TEST_F(Files, SignalDuringAWriteRemovesTheTemporary) {
  const std::string path = at("out.bin");
  std::ofstream(path) << "old";
  for (const int sig : {SIGTERM, SIGINT}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      write_atomically(path, [&](const std::string& temp) {
        std::ofstream(temp) << "half-written";
        ::raise(sig);
      });
      ::_exit(0);  // not reached: the signal ends the child
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
    std::vector<std::string> left;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) left.push_back(e.path().filename().string());
    EXPECT_EQ(left, std::vector<std::string>{"out.bin"}) << "signal " << sig;
    std::ifstream in(path);
    std::string text;
    in >> text;
    EXPECT_EQ(text, "old");
  }
}

}  // namespace
}  // namespace felt
