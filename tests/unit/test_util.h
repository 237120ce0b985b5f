// Shared helpers for unit tests: compiled probes, random points, finite differences,
// scratch directories.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "field/eval_batch.h"
#include "field/evaluate.h"
#include "math/hash_rng.h"
#include "test_paths.h"

namespace felt::test {

inline constexpr double kPi = std::numbers::pi;

// The problem sizes a test runs at, chosen when it runs: FELT_TEST_SIZE=full (the
// default) or small. The sanitizer presets ask for small ones (their builds run the same
// code some 10-50 times slower), and so does every reduced form of a study
// (docs/testing.md); a test asserts at each size what holds there.
inline bool full_size() {
  static const bool full = [] {
    const char* size = std::getenv("FELT_TEST_SIZE");
    if (size == nullptr || *size == 0 || std::string_view(size) == "full") return true;
    if (std::string_view(size) == "small") return false;
    std::fprintf(stderr, "FELT_TEST_SIZE is '%s': it must be full or small\n", size);
    std::exit(2);
  }();
  return full;
}

// Whether this program was built with AddressSanitizer or ThreadSanitizer: they keep
// freed memory in quarantine, so a test that measures resident memory cannot there.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizerBuild = true;
#else
constexpr bool kSanitizerBuild = false;
#endif

// A field compiled once and evaluated at single points.
class Probe {
 public:
  explicit Probe(const Field& f) : program_(compile({f})), eval_(program_), type_(f.type()) {}
  FieldValue operator()(const Vec3& p) {
    FieldValue r;
    r.type = type_;
    float* outs[9];
    for (size_t k = 0; k < program_.output_count(); ++k) outs[k] = &r.v[k];
    eval_.eval(&p.x, &p.y, &p.z, 1, outs);
    return r;
  }
  float s(const Vec3& p) { return (*this)(p).scalar(); }
  Vec3 v(const Vec3& p) { return (*this)(p).vector(); }
  Mat3 m(const Vec3& p) { return (*this)(p).matrix(); }
  const Tape& program() const { return program_; }

 private:
  Tape program_;
  BatchEvaluator eval_;
  FieldType type_;
};

// Deterministic pseudo-random points in the box [lo, hi]^3.
inline std::vector<Vec3> random_points(size_t n, float lo, float hi, uint32_t seed = 1) {
  std::vector<Vec3> pts;
  for (uint32_t i = 0; i < n; ++i) {
    const float a = unit_float(hash32(seed, i, 0)), b = unit_float(hash32(seed, i, 1)),
                c = unit_float(hash32(seed, i, 2));
    pts.push_back({lo + (hi - lo) * a, lo + (hi - lo) * b, lo + (hi - lo) * c});
  }
  return pts;
}

// Fourth-order central difference of component `c` along `axis`, on the float evaluator.
inline float fd(Probe& p, const Vec3& x, int axis, int c, float h) {
  auto at = [&](float t) {
    Vec3 y = x;
    y[axis] += t;
    return double(p(y).v[size_t(c)]);
  };
  return float((-at(2 * h) + 8 * at(h) - 8 * at(-h) + at(-2 * h)) / (12.0 * double(h)));
}

// True where finite differences with steps h, h/2 and h/4 agree: the function is smooth
// at the stencil's scale (no kink of abs/min/max or noise-cell boundary inside it).
inline bool smooth_at(Probe& p, const Vec3& x, int axis, int c, float h) {
  const float a = fd(p, x, axis, c, h), b = fd(p, x, axis, c, h / 2), d = fd(p, x, axis, c, h / 4);
  const float tol = 1e-3f * (1 + std::fabs(b));
  return std::fabs(a - b) <= tol && std::fabs(b - d) <= tol;
}

inline ::testing::AssertionResult near_rel(float a, float b, float rel, float abs_tol = 0) {
  const float tol = abs_tol + rel * std::max(std::fabs(a), std::fabs(b));
  if (std::fabs(a - b) <= tol || (std::isnan(a) && std::isnan(b))) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " vs " << b << " (difference " << a - b << ", tolerance " << tol << ")";
}

// A test with a fresh directory of its own under the build's tmp/, removed afterwards,
// so tests never write into the checkout or into each other's files.
class ScratchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(FELT_TEST_TMPDIR) /
           (std::string(::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string at(const std::string& name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

}  // namespace felt::test
