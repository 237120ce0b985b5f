// The compiled backend (field/compiled.h): kernels give the interpreter's bits for every
// tape op, leaves (values and derivatives) and special values; the disk cache is shared
// by processes, survives concurrent writers, and rebuilds a corrupt or stale entry.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <vector>

#include "field/compiled.h"
#include "field/eval_batch.h"
#include "grid/cache.h"
#include "math/hash_rng.h"
#include "noise/noise_fields.h"
#include "render/renderer.h"
#include "test_util.h"

namespace felt {
namespace {

namespace fs = std::filesystem;

// Fields that together use every tape op, noise and cache leaves with derivatives, and
// multi-component results.
std::vector<Field> every_op() {
  const Field x = identity();
  const Field a = component(x, 0), b = component(x, 1), c = component(x, 2);
  const Domain d({-2, -2, -2}, {4, 4, 4}, {0.1f, 0.2f, 0.3f}, {0.25f, 0.25f, 0.25f});
  const Field cached = grid_field(sample_to_grid(sin(Field(3.0f) * a) * b + c, d, 0.5f));
  return {a + b,       a - b,        a * b,           a / b,        -a,
          abs(a),      sqrt(a),      exp(a),          log(a),       sin(a),
          acos(a),     asin(a),      tan(a),          floor(a),     cos(a),
          sign(a),     mask(a),      pow(a, b),       min(a, b),    max(a, b),
          atan2(a, b), mod(a, b),    select(a, b, c), perlin(3),    grad(perlin(3)),
          cached,      grad(cached), worley(2),       normalize(x), clamp(a * b, Field(-0.5f), Field(0.5f)) + c};
}

// Points over the ops' domains and their edges: zeros of both signs, infinities, NaN.
void points(std::vector<float>& x, std::vector<float>& y, std::vector<float>& z) {
  const float special[] = {0.0f,   -0.0f, 1.0f, -1.0f, INFINITY, -INFINITY, std::numeric_limits<float>::quiet_NaN(),
                           1e-30f, 3.5f};
  for (const float u : special)
    for (const float v : special) x.push_back(u), y.push_back(v), z.push_back(0.25f);
  for (uint32_t i = 0; i < 3000; ++i) {
    x.push_back(-3 + 6 * unit_float(hash32(5, i, 0)));
    y.push_back(-3 + 6 * unit_float(hash32(5, i, 1)));
    z.push_back(-3 + 6 * unit_float(hash32(5, i, 2)));
  }
}

// The contract (field/compiled.h): the same bits, except which NaN a NaN is.
bool same_or_nan(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

std::vector<float> run(PointEvaluator& ev, const Tape& tape, const std::vector<float>& x, const std::vector<float>& y,
                       const std::vector<float>& z) {
  const size_t n = x.size();
  std::vector<float> out(tape.output_count() * n);
  std::vector<float*> outs;
  for (size_t k = 0; k < tape.output_count(); ++k) outs.push_back(out.data() + k * n);
  ev.eval(x.data(), y.data(), z.data(), n, outs.data());
  return out;
}

// Each test's kernels in a cache of its own, in its scratch directory.
class Compiled : public test::ScratchTest {
 protected:
  void SetUp() override {
    ScratchTest::SetUp();
    cache_ = dir_ / "kernels";
    setenv("FELT_KERNEL_CACHE", cache_.c_str(), 1);
  }
  void TearDown() override {
    unsetenv("FELT_KERNEL_CACHE");
    ScratchTest::TearDown();
  }
  fs::path cache_;
};

TEST_F(Compiled, KernelsGiveTheInterpretersBits) {
  const Tape tape = compile(every_op());
  std::string why;
  const auto kernel = compile_kernel(tape, &why);
  ASSERT_TRUE(kernel) << why;
  std::vector<float> x, y, z;
  points(x, y, z);
  BatchEvaluator interp(tape);
  const auto compiled = make_compiled_evaluator(tape, kernel);
  const std::vector<float> want = run(interp, tape, x, y, z), got = run(*compiled, tape, x, y, z);
  ASSERT_EQ(want.size(), got.size());
  for (size_t i = 0; i < want.size(); ++i)
    ASSERT_TRUE(same_or_nan(want[i], got[i]))
        << "output " << i / x.size() << " at point " << i % x.size() << ": " << got[i] << ", interpreter " << want[i];
}

// Runs `body` in a child process; its exit status (0: it held).
template <class Body>
int in_child(Body body) {
  const pid_t pid = fork();
  if (pid == 0) _exit(body() ? 0 : 1);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 2;
}

// In a fresh process: compile or load the kernel; its bits against the interpreter's.
bool kernel_bits_match(const Tape& tape) {
  const auto kernel = compile_kernel(tape);
  if (!kernel) return false;
  std::vector<float> x, y, z;
  points(x, y, z);
  BatchEvaluator interp(tape);
  const auto compiled = make_compiled_evaluator(tape, kernel);
  const std::vector<float> a = run(interp, tape, x, y, z), b = run(*compiled, tape, x, y, z);
  for (size_t i = 0; i < a.size(); ++i)
    if (!same_or_nan(a[i], b[i])) return false;
  return true;
}

ino_t inode(const fs::path& p) {
  struct stat st {};
  return stat(p.c_str(), &st) == 0 ? st.st_ino : 0;
}

TEST_F(Compiled, TheCacheIsSharedAndRebuildsWhatItCannotTrust) {
  const Tape tape = compile({sqrt(abs(component(identity(), 0))) * perlin(1) + Field(0.5f)});
  // A first process compiles the kernel into the cache; a second loads it unchanged.
  ASSERT_EQ(in_child([&] { return kernel_bits_match(tape); }), 0);
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(cache_)) entries.push_back(e.path());
  ASSERT_EQ(entries.size(), 1u) << "only the kernel, no temporaries";
  const fs::path entry = entries[0];
  const ino_t first = inode(entry);
  ASSERT_EQ(in_child([&] { return kernel_bits_match(tape); }), 0);
  EXPECT_EQ(inode(entry), first) << "loaded, not rebuilt";
  // A corrupt entry is rebuilt, never loaded.
  { std::ofstream(entry, std::ios::trunc) << "not a shared object"; }
  ASSERT_EQ(in_child([&] { return kernel_bits_match(tape); }), 0);
  EXPECT_NE(fs::file_size(entry), 19u);
  // A stale entry (another tape's kernel under this name) is rebuilt too.
  const Tape other = compile({Field(2.0f) * component(identity(), 1)});
  ASSERT_EQ(in_child([&] { return kernel_bits_match(other); }), 0);
  fs::path other_entry;
  for (const auto& e : fs::directory_iterator(cache_))
    if (e.path() != entry) other_entry = e.path();
  ASSERT_FALSE(other_entry.empty());
  fs::copy_file(other_entry, entry, fs::copy_options::overwrite_existing);
  ASSERT_EQ(in_child([&] { return kernel_bits_match(tape); }), 0);
  // Processes writing the same entry at once all get a working kernel.
  const Tape shared = compile({min(component(identity(), 0), component(identity(), 2)) * Field(3.0f)});
  std::vector<pid_t> children;
  for (int c = 0; c < 4; ++c) {
    const pid_t pid = fork();
    if (pid == 0) _exit(kernel_bits_match(shared) ? 0 : 1);
    children.push_back(pid);
  }
  for (const pid_t pid : children) {
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  for (const auto& e : fs::directory_iterator(cache_))
    EXPECT_EQ(e.path().extension(), ".so") << "a temporary was left: " << e.path();
}

// A long arithmetic tape (about 1600 instructions, no leaves).
Field long_sum() {
  const Field x = identity();
  Field sum(0.0f);
  for (int i = 0; i < 200; ++i) {
    const Field d = x - Field(Vec3(0.01f * float(i), -0.02f * float(i), 0.5f));
    sum = sum + Field(1.0f / float(1 + i)) * dot(d, d);
  }
  return sum;
}

size_t kernels_in(const fs::path& cache) {
  size_t n = 0;
  if (fs::exists(cache))
    for (const auto& e : fs::directory_iterator(cache)) n += e.path().extension() == ".so";
  return n;
}

// FELT_BACKEND=auto, the default (the tests run without it): a long arithmetic tape over
// a million cells is compiled, a short one is not, and either gives the interpreter's
// values.
TEST_F(Compiled, CachewriteCompilesWhereItPays) {
  if (const char* b = std::getenv("FELT_BACKEND"); b && *b) GTEST_SKIP() << "FELT_BACKEND=" << b << " forces a backend";
  const Field x = identity();
  const Field sum = long_sum();
  const Domain d({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.02f, 0.02f, 0.02f});  // 100^3 cells
  auto kernels = [&] { return kernels_in(cache_); };
  const GridRef small = sample_to_grid(dot(x, x), d);
  EXPECT_EQ(kernels(), 0u) << "a short tape is interpreted";
  const GridRef big = sample_to_grid(sum, d);
  EXPECT_EQ(kernels(), 1u) << "a long arithmetic tape over 10^6 cells is compiled";
  const Tape tape = compile({sum});
  BatchEvaluator interp(tape);
  for (uint32_t q = 0; q < 2000; ++q) {
    const int64_t i = hash32(4, q, 0) % 100, j = hash32(4, q, 1) % 100, k = hash32(4, q, 2) % 100;
    const Vec3 p = d.cell_center(i, j, k);
    float v;
    float* o = &v;
    interp.eval(&p.x, &p.y, &p.z, 1, &o);
    ASSERT_TRUE(same_or_nan(v, big->at(i, j, k))) << i << " " << j << " " << k;
  }
}

// The renderer compiles its density's full tape where its estimated points repay it
// (pixels and steps through the occupied bounds), and not for a small render; the
// compiled render's rows are the interpreted render's bits.
TEST_F(Compiled, RenderCompilesWhereItPays) {
  if (const char* b = std::getenv("FELT_BACKEND"); b && *b) GTEST_SKIP() << "FELT_BACKEND=" << b << " forces a backend";
  const Field sum = long_sum();
  RenderInputs in;
  in.density = Field(60.0f) * exp(Field(-0.01f) * sum);  // opaque within a few steps
  in.emission = Field(Vec3(0.3f, 0.2f, 0.1f));
  RenderSettings s;
  s.bounds = Domain({-1, -1, -1}, {2, 2, 2}, {0, 0, 0}, {0.05f, 0.05f, 0.05f});
  s.step = 0.05f;
  auto kernels = [&] { return kernels_in(cache_); };
  RenderStats small_stats, big_stats;
  render(Camera::perspective({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 40, 16, 16), in, {}, s, &small_stats);
  EXPECT_EQ(kernels(), 0u) << "16x16 pixels of 70 steps do not repay a compile";
  EXPECT_FALSE(small_stats.compiled_density);
  s.step = 0.002f;  // about 1700 steps through the bounds: 10^8 points expected at 256x256
  const Camera cam = Camera::perspective({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 40, 256, 256);
  const Image compiled = render(cam, in, {}, s, &big_stats);
  EXPECT_EQ(kernels(), 1u);
  EXPECT_TRUE(big_stats.compiled_density);
  set_backend(Backend::Interp);
  s.strips = 8;  // the top eighth of the rows, interpreted: a strip has the whole image's bits
  const Image interpreted = render(cam, in, {}, s);
  set_backend(Backend::Auto);
  ASSERT_EQ(interpreted.rgba.size() * 8, compiled.rgba.size());
  EXPECT_TRUE(std::equal(interpreted.rgba.begin(), interpreted.rgba.end(), compiled.rgba.begin()));
}

}  // namespace
}  // namespace felt
