// Arrays of plain numbers stored as numbers, everything else as Values.
#include "lang/value.h"

namespace felt::lang {

Array::Array(Kind element) {
  switch (element) {
    case Kind::Float: items_ = std::vector<float>(); break;
    case Kind::Int: items_ = std::vector<int64_t>(); break;
    case Kind::Vector: items_ = std::vector<Vec3>(); break;
    default: break;
  }
}

size_t Array::size() const {
  return std::visit([](const auto& items) { return items.size(); }, items_);
}

Value Array::operator[](size_t i) const {
  return std::visit([i](const auto& items) { return Value(items[i]); }, items_);
}

namespace {

// A Value as an element of plain storage: the checker has converted it to the array's
// element type (an int for a float[] is read as the float it promotes to).
template <class T>
T plain(const Value& v);
template <>
float plain<float>(const Value& v) {
  return v.as_float();
}
template <>
int64_t plain<int64_t>(const Value& v) {
  return v.as_int();
}
template <>
Vec3 plain<Vec3>(const Value& v) {
  return v.as_vector();
}
template <>
Value plain<Value>(const Value& v) {
  return v;
}

}  // namespace

void Array::set(size_t i, const Value& v) {
  std::visit([&](auto& items) { items[i] = plain<typename std::decay_t<decltype(items)>::value_type>(v); }, items_);
}

void Array::push_back(const Value& v) {
  std::visit([&](auto& items) { items.push_back(plain<typename std::decay_t<decltype(items)>::value_type>(v)); },
             items_);
}

void Array::reserve(size_t n) {
  std::visit([n](auto& items) { items.reserve(n); }, items_);
}

void Array::resize(size_t n, const Value& fill) {
  std::visit([&](auto& items) { items.resize(n, plain<typename std::decay_t<decltype(items)>::value_type>(fill)); },
             items_);
}

size_t Array::element_bytes() const {
  return std::visit([](const auto& items) { return sizeof(typename std::decay_t<decltype(items)>::value_type); },
                    items_);
}

}  // namespace felt::lang
