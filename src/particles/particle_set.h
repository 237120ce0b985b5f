// Particle sets: positions with named per-particle attributes, the `particles` of scripts.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "math/vec3.h"

namespace felt {

struct ParticleSet {
  std::vector<Vec3> positions;
  // Per-particle attributes by name, each the size of `positions`. A name is either
  // scalar or vector, never both.
  std::map<std::string, std::vector<float>> scalars;
  std::map<std::string, std::vector<Vec3>> vectors;

  size_t count() const { return positions.size(); }
  bool has(const std::string& name) const { return scalars.count(name) || vectors.count(name); }

  // The attribute, or felt::Error naming the attributes the set has.
  const std::vector<float>& scalar(const std::string& name) const;
  const std::vector<Vec3>& vector(const std::string& name) const;
  // Sets (replacing) an attribute; throws for a wrong size, an empty name, "position",
  // or a name already used by the other kind.
  void set_scalar(const std::string& name, std::vector<float> values);
  void set_vector(const std::string& name, std::vector<Vec3> values);

  // The particles whose `keep` entry is true, attributes and order kept.
  ParticleSet subset(const std::vector<bool>& keep) const;
  // Throws felt::Error naming the first particle with a non-finite position, the first
  // inconsistent attribute size, or more than kMostParticleAttributes attributes.
  void validate() const;
  // "12 particles (density, radius; velocity)"
  std::string describe() const;
};

using ParticlesRef = std::shared_ptr<const ParticleSet>;

// Attributes a particle set may carry, scalars and vectors together: far more than any
// simulation writes, and few enough for OpenVDB, whose point grids add attributes one
// at a time at a cost that grows with those already there (20000 took minutes to write).
constexpr size_t kMostParticleAttributes = 1024;

// A per-particle radius: the "radius" attribute, or `radius` for all where it is
// positive (it then overrides the attribute). Every radius must lie in
// [kLeastParticleRadius, kMostParticleRadius]: the kernels divide by r^2 in float, and a
// radius far below the particles' spacing would ask for more index cells than exist.
constexpr float kLeastParticleRadius = 1e-12f, kMostParticleRadius = 1e12f;
std::vector<float> particle_radii(const ParticleSet& p, float radius, const std::string& who);
// Particle fields index positions within kMostParticleCoordinate of the origin (the
// squared distances of their kernels stay finite); felt::Error naming the first beyond.
constexpr float kMostParticleCoordinate = 1e18f;

}  // namespace felt
