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
#include "lang/types.h"
#include "math/domain.h"
#include "particles/particle_set.h"
#include "render/camera.h"
#include "render/renderer.h"

namespace felt::lang {

class Array;

// Arrays have value semantics, copied on write: assignment shares one, and writing an
// element of one that another name holds copies it first (Interpreter::assign). Caches
// are shared objects that cachewrite mutates.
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

// An array's elements. int[], float[] and vector[] hold plain numbers (8, 4 and 12 bytes
// an element, against a Value's 120); every other kind holds Values. Elements are read
// by value (a Value made on the fly for the plain kinds) and written with set().
class Array {
 public:
  explicit Array(Kind element = Kind::Error);  // Error: an array of no element type yet (Values)
  explicit Array(std::vector<float> values) : items_(std::move(values)) {}
  explicit Array(std::vector<int64_t> values) : items_(std::move(values)) {}
  explicit Array(std::vector<Vec3> values) : items_(std::move(values)) {}

  size_t size() const;
  bool empty() const { return size() == 0; }
  Value operator[](size_t i) const;
  void set(size_t i, const Value& v);
  void push_back(const Value& v);
  void reserve(size_t n);
  void resize(size_t n, const Value& fill);
  size_t element_bytes() const;  // what one more element costs
  // The plain storage, or nullptr for another kind: the builtins' and Python's fast paths.
  const std::vector<float>* floats() const { return std::get_if<std::vector<float>>(&items_); }
  const std::vector<int64_t>* ints() const { return std::get_if<std::vector<int64_t>>(&items_); }
  const std::vector<Vec3>* vectors() const { return std::get_if<std::vector<Vec3>>(&items_); }

  class const_iterator {
   public:
    const_iterator(const Array* a, size_t i) : a_(a), i_(i) {}
    Value operator*() const { return (*a_)[i_]; }
    const_iterator& operator++() {
      ++i_;
      return *this;
    }
    bool operator!=(const const_iterator& o) const { return i_ != o.i_; }

   private:
    const Array* a_;
    size_t i_;
  };
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size()}; }

 private:
  std::variant<std::vector<Value>, std::vector<float>, std::vector<int64_t>, std::vector<Vec3>> items_;
};

}  // namespace felt::lang
