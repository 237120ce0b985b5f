// Convenient evaluation of fields at points: probes, tests, and parallel point sets.
#pragma once

#include <array>
#include <vector>

#include "field/tape.h"
#include "math/mat3.h"

namespace felt {

struct FieldValue {
  FieldType type = FieldType::Scalar;
  std::array<float, 9> v{};

  float scalar() const { return v[0]; }
  Vec3 vector() const { return {v[0], v[1], v[2]}; }
  Mat3 matrix() const {
    Mat3 m;
    for (int i = 0; i < 9; ++i) m.m[i / 3][i % 3] = v[size_t(i)];
    return m;
  }
};

// Compiles and evaluates one field at one point (a probe; not for inner loops).
FieldValue evaluate(const Field& f, const Vec3& p);

// Evaluates a compiled program at many points in parallel; result[k * n + i] is output
// component k at point i. Bit-identical for any thread count.
std::vector<float> evaluate_points(const Tape& program, const std::vector<Vec3>& points);

// The same over n points stored x, y, z, x, y, z, ... (a NumPy (n, 3) array), writing
// out[i * output_count + k]: point-major, the layout of a NumPy (n,), (n, 3) or
// (n, 3, 3) result. Bit-identical to the above and for any thread count.
void evaluate_points(const Tape& program, const float* xyz, size_t n, float* out);

}  // namespace felt
