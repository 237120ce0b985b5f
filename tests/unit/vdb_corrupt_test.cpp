// Damaged .vdb files: every one is refused with a reason (or, where the damage lands in
// voxel values, read as what it now says); none crashes, and none makes OpenVDB
// allocate more than its size can explain.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "grid/cache.h"
#include "grid/vdb_check.h"
#include "grid/vdb_io.h"
#include "math/hash_rng.h"
#include "noise/noise_fields.h"
#include "test_util.h"
#include "util/allocation_budget.h"
#include "util/error.h"

namespace felt {
namespace {

class VdbCorrupt : public test::ScratchTest {
 protected:
  void SetUp() override {
    ScratchTest::SetUp();
    const Domain d({0, 0, 0}, {1, 1, 1}, {0, 0, 0}, {1.0f / 24, 1.0f / 24, 1.0f / 24});
    write_vdb(at("good.vdb"), {{"density", sample_to_grid(perlin() * 4.0f, d)},
                               {"vel", sample_to_grid(make_vector(Field(1.0f), Field(2.0f), Field(3.0f)), d)}});
    std::ifstream in(at("good.vdb"), std::ios::binary);
    good_.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::string write(const std::string& bytes) {
    const std::string path = at("damaged.vdb");
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return path;
  }
  // Reads both grids; "" if they read, else the message.
  std::string read(const std::string& path) {
    try {
      read_vdb(path, "density");
      read_vdb(path, "vel");
      return "";
    } catch (const Error& e) { return e.what(); }
  }
  std::string good_;
};

TEST_F(VdbCorrupt, TheGoodFileReadsAndItsCheckedCopyDropsOnlyTheDelayedLoadIndex) {
  EXPECT_EQ(read(at("good.vdb")), "");
  const std::string copy = checked_vdb_bytes(at("good.vdb"));
  EXPECT_LT(copy.size(), good_.size()) << "OpenVDB writes a __delayedload index per grid";
  EXPECT_EQ(copy.find("__delayedload"), std::string::npos);
  EXPECT_NE(good_.find("__delayedload"), std::string::npos);
}

TEST_F(VdbCorrupt, ShortAndForeignFilesSayWhatTheyAre) {
  EXPECT_NE(read(write(good_.substr(0, 8))).find("it is too short to be a VDB file"), std::string::npos);
  EXPECT_NE(read(write(std::string(200, 'x'))).find("it is not a VDB file (no VDB magic number)"), std::string::npos);
  std::string future = good_;
  future[8] = char(250);  // file version 250
  EXPECT_NE(read(write(future)).find("its format version 250 is not one FELT reads (221 to 224)"), std::string::npos);
}

TEST_F(VdbCorrupt, EveryTruncationIsRefusedAsTruncated) {
  for (size_t n = 0; n < good_.size(); n += n < 400 ? 1 : 61) {
    const std::string why = read(write(good_.substr(0, n)));
    ASSERT_FALSE(why.empty()) << "a prefix of " << n << " bytes read";
    const bool named = why.find("truncated") != std::string::npos || why.find("too short") != std::string::npos;
    EXPECT_TRUE(named) << n << " bytes: " << why;
    EXPECT_LT(why.size(), 400u) << why;
  }
}

TEST_F(VdbCorrupt, DamagedBytesNeverCrashOrExhaustMemory) {
  // Truncations padded back to full length with random bytes, and random bytes written
  // over random runs: refused, or read (damage within voxel data reads as other values).
  int refused = 0, trials = 0;
  for (uint32_t t = 0; t < 300; ++t, ++trials) {
    std::string bytes = good_;
    const size_t from = hash32(7, t, 0) % bytes.size();
    const size_t len = t % 2 ? bytes.size() - from : 1 + hash32(7, t, 1) % 16;
    for (size_t i = from; i < from + len && i < bytes.size(); ++i) bytes[i] = char(hash32(7, t, uint32_t(i)) & 0xff);
    const std::string why = read(write(bytes));
    refused += !why.empty();
    EXPECT_LT(why.size(), 400u) << why;
  }
  EXPECT_GT(refused, trials / 4) << "most damage outside voxel values is noticed";
}

TEST_F(VdbCorrupt, BudgetRefusesWhatExceedsItAndOnlyWhileItLasts) {
  // Called as functions: new-expressions of unused memory may be elided.
  constexpr size_t kTwoMiB = size_t(2) << 20;
  {
    AllocationBudget budget(size_t(3) << 20);
    void* first = ::operator new(kTwoMiB);
    EXPECT_FALSE(budget.exceeded());
    EXPECT_THROW(::operator delete(::operator new(kTwoMiB)), std::bad_alloc) << "4 MiB in all exceeds 3";
    EXPECT_TRUE(budget.exceeded());
    EXPECT_EQ(::operator new(kTwoMiB, std::nothrow), nullptr);
    ::operator delete(first);
  }
  void* after = ::operator new(kTwoMiB);
  EXPECT_NE(after, nullptr);
  ::operator delete(after);
}

}  // namespace
}  // namespace felt
