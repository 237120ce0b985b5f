// Runtime values of the interpreter.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "field/field.h"
#include "geom/mesh.h"
#include "grid/cache.h"
#include "math/domain.h"
#include "particles/particle_set.h"
#include "render/camera.h"
#include "render/renderer.h"

namespace felt::lang {

struct Value;
using Array = std::vector<Value>;

// Arrays have value semantics (assignment copies; elements are handles, so copies are
// cheap); caches are shared objects that cachewrite mutates.
struct Value {
  std::variant<std::monostate, int64_t, float, bool, std::string, Vec3, Mat3, Field, Domain, std::shared_ptr<Cache>,
               std::shared_ptr<Array>, Camera, Light, std::shared_ptr<const Mesh>, ParticlesRef>
      v;

  Value() = default;
  template <class T>
  Value(T x) : v(std::move(x)) {}   // NOLINT: implicit from any alternative
  Value(double x) : v(float(x)) {}  // NOLINT: a C++ double literal is a FELT float

  int64_t as_int() const { return std::get<int64_t>(v); }
  // FELT floats are float32 everywhere (plain numbers, folded constants, fields), so an
  // expression gives the same bits however it is computed (field/scalar_ops.h).
  float as_float() const {
    return std::holds_alternative<int64_t>(v) ? float(std::get<int64_t>(v)) : std::get<float>(v);
  }
  bool as_bool() const { return std::get<bool>(v); }
  const std::string& as_string() const { return std::get<std::string>(v); }
  const Vec3& as_vector() const { return std::get<Vec3>(v); }
  const Mat3& as_matrix() const { return std::get<Mat3>(v); }
  const Field& as_field() const { return std::get<Field>(v); }
  const Domain& as_domain() const { return std::get<Domain>(v); }
  const std::shared_ptr<Cache>& as_cache() const { return std::get<std::shared_ptr<Cache>>(v); }
  const std::shared_ptr<Array>& as_array() const { return std::get<std::shared_ptr<Array>>(v); }
  const Camera& as_camera() const { return std::get<Camera>(v); }
  const Light& as_light() const { return std::get<Light>(v); }
  const Mesh& as_shape() const { return *std::get<std::shared_ptr<const Mesh>>(v); }
  const ParticleSet& as_particles() const { return *std::get<ParticlesRef>(v); }
};

}  // namespace felt::lang
