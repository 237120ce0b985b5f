// Wisps (Tessendorf's FSPN wisps, docs/particles.md): every guide particle spawns
// children on a unit sphere, displaced radially and in space by fractal sums of Perlin
// noise, with heavy-tailed (Levy) radial jumps and a correlated walk from child to
// child. Children are never stored: each is a pure function of (seed, guide, index),
// generated walk by walk in parallel and splatted straight into a grid.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "grid/grid_data.h"
#include "particles/particle_set.h"

namespace felt {

struct WispParams {
  int64_t children = 100000;  // per guide
  float octaves = 3, freq = 1, fjump = 2, rough = 0.5f;
  float clump = 1;         // exponent of the radial displacement |1 + FS|^clump
  float amplitude = 0.5f;  // spatial displacement, in guide radii
  float levy = 0;          // scale of the heavy-tailed radial jumps, in guide radii
  float levyalpha = 1.5f;  // their tail index: P(jump > levy x) = (1 + x)^-levyalpha
  float corr = 0;          // mean cosine between consecutive children's directions, in [0, 1]
  uint32_t seed = 0;
  // Throws felt::Error naming a parameter out of range.
  void validate() const;
};

// Children come in walks of kWalkLength; each walk starts afresh (an independent direction).
inline constexpr int64_t kWalkLength = 4096;

// The guides' attributes a wisp reads: radius (its sphere, required unless the
// fallback is positive), density (mean density of its children over the sphere, 1),
// id (its random numbers and noise, else its index).
class WispGenerator {
 public:
  WispGenerator(const ParticleSet& guides, const WispParams& params, float radius_fallback);

  size_t guides() const { return centre_.size(); }
  const WispParams& params() const { return p_; }
  // Child positions first .. first + count - 1 of guide g, within one walk.
  void children(size_t g, int64_t first, int64_t count, Vec3* out) const;
  // The direction and the radial distance of a child before the spatial displacement
  // (for tests: with octaves 0 every radial distance is 1 plus its Levy jump).
  void sphere_points(size_t g, int64_t first, int64_t count, Vec3* direction, float* radial) const;
  // Mass of each child of guide g: density * (4/3) pi radius^3 / children.
  double child_mass(size_t g) const;

 private:
  WispParams p_;
  std::vector<Vec3> centre_;
  std::vector<float> radius_, density_;
  std::vector<uint32_t> id_;
  const std::array<uint8_t, 512>* perm_;  // Perlin's permutation for the seed
};

struct WispStats {
  int64_t generated = 0;
  int64_t rasterised = 0;  // children whose splat lies wholly in the domain
  int64_t clipped = 0;     // partly or wholly outside: their mass there is lost
  double mass = 0;         // mass in the grid
};

// The children's density on `domain` (a fog volume, background 0): each child's mass
// spread over its 8 nearest cell centres (trilinear weights), summed in 64-bit fixed
// point, so every thread count gives the same bits and each child's mass is kept exactly.
GridRef rasterize_wisps(const WispGenerator& wisps, const Domain& domain, WispStats* stats = nullptr);

}  // namespace felt
