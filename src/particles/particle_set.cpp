// ParticleSet: attribute bookkeeping with errors that name what a set has.
#include "particles/particle_set.h"

#include <cctype>
#include <cmath>
#include <cstdio>

#include "util/error.h"

namespace felt {

namespace {

// The first 20 names, then how many more: a message stays readable for any set.
std::string attribute_names(const ParticleSet& p) {
  constexpr size_t kMostNamed = 20;
  std::string s;
  size_t named = 0;
  auto add = [&](const std::string& n, const char* kind) {
    if (named++ < kMostNamed) s += (s.empty() ? "" : ", ") + n + kind;
  };
  for (const auto& [n, v] : p.scalars) add(n, "");
  for (const auto& [n, v] : p.vectors) add(n, " (vector)");
  if (named > kMostNamed) s += " and " + std::to_string(named - kMostNamed) + " more";
  return s.empty() ? "none" : s;
}

template <class T>
const std::vector<T>& find(const std::map<std::string, std::vector<T>>& m, const ParticleSet& p,
                           const std::string& name, const char* kind) {
  const auto it = m.find(name);
  if (it != m.end()) return it->second;
  throw Error("the particles have no " + std::string(kind) + " attribute '" + name + "' (they have " +
              attribute_names(p) + ")");
}

void check_name(const ParticleSet& p, const std::string& name, size_t size, bool vector) {
  if (name.empty()) throw Error("a particle attribute needs a name");
  // Names go into .ply headers and point grids as they are.
  for (const char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      throw Error("attribute name '" + name + "': use letters, digits and '_' only");
  if (name == "position" || name == "P")
    throw Error("'" + name + "' is the particles' position, not an attribute: move them with advect");
  if (size != p.count())
    throw Error("attribute '" + name + "' has " + std::to_string(size) + " values for " + std::to_string(p.count()) +
                " particles");
  if (vector ? p.scalars.count(name) : p.vectors.count(name))
    throw Error("attribute '" + name + "' is already a " + (vector ? "scalar" : "vector") + " attribute");
  if (!p.scalars.count(name) && !p.vectors.count(name) &&
      p.scalars.size() + p.vectors.size() >= kMostParticleAttributes)
    throw Error("attribute '" + name + "': the particles already carry " + std::to_string(kMostParticleAttributes) +
                " attributes, the most supported");
}

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

const std::vector<float>& ParticleSet::scalar(const std::string& name) const {
  return find(scalars, *this, name, "scalar");
}
const std::vector<Vec3>& ParticleSet::vector(const std::string& name) const {
  return find(vectors, *this, name, "vector");
}

void ParticleSet::set_scalar(const std::string& name, std::vector<float> values) {
  check_name(*this, name, values.size(), false);
  scalars[name] = std::move(values);
}

void ParticleSet::set_vector(const std::string& name, std::vector<Vec3> values) {
  check_name(*this, name, values.size(), true);
  vectors[name] = std::move(values);
}

ParticleSet ParticleSet::subset(const std::vector<bool>& keep) const {
  FELT_ASSERT(keep.size() == count());
  ParticleSet out;
  auto pick = [&](const auto& from, auto& to) {
    for (size_t i = 0; i < from.size(); ++i)
      if (keep[i]) to.push_back(from[i]);
  };
  pick(positions, out.positions);
  for (const auto& [n, v] : scalars) pick(v, out.scalars[n]);
  for (const auto& [n, v] : vectors) pick(v, out.vectors[n]);
  return out;
}

void ParticleSet::validate() const {
  for (size_t i = 0; i < positions.size(); ++i)
    if (!finite(positions[i])) throw Error("particle " + std::to_string(i) + " has a position that is not finite");
  for (const auto& [n, v] : scalars)
    if (v.size() != count()) throw Error("attribute '" + n + "' has the wrong number of values");
  for (const auto& [n, v] : vectors)
    if (v.size() != count()) throw Error("attribute '" + n + "' has the wrong number of values");
  if (scalars.size() + vectors.size() > kMostParticleAttributes)
    throw Error("the particles carry " + std::to_string(scalars.size() + vectors.size()) + " attributes; at most " +
                std::to_string(kMostParticleAttributes) + " are supported");
}

std::string ParticleSet::describe() const {
  std::string s = std::to_string(count()) + " particles";
  std::string names;
  for (const auto& [n, v] : scalars) names += (names.empty() ? "" : ", ") + n;
  std::string vnames;
  for (const auto& [n, v] : vectors) vnames += (vnames.empty() ? "" : ", ") + n;
  if (!vnames.empty()) names += (names.empty() ? "" : "; ") + vnames;
  return names.empty() ? s : s + " (" + names + ")";
}

std::vector<float> particle_radii(const ParticleSet& p, float radius, const std::string& who) {
  auto usable = [](float r) { return r >= kLeastParticleRadius && r <= kMostParticleRadius; };
  auto text = [](float r) {
    char s[32];
    std::snprintf(s, sizeof s, "%g", double(r));
    return std::string(s);
  };
  const std::string range =
      "radii must lie between " + text(kLeastParticleRadius) + " and " + text(kMostParticleRadius);
  std::vector<float> r;
  if (radius > 0 || !p.scalars.count("radius")) {
    if (!(radius > 0) || !std::isfinite(radius))
      throw Error(who + ": the particles have no 'radius' attribute, so give radius = a positive number");
    if (!usable(radius)) throw Error(who + ": radius " + text(radius) + " is out of range: " + range);
    r.assign(p.count(), radius);
    return r;
  }
  r = p.scalars.at("radius");
  for (size_t i = 0; i < r.size(); ++i)
    if (!usable(r[i]))
      throw Error(who + ": particle " + std::to_string(i) + " has radius " + text(r[i]) + "; " + range);
  return r;
}

}  // namespace felt
