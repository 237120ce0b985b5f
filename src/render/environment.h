// The light that surrounds the volume from far away, for render(..., integrator =
// "volpath"): black, a constant sky, a gradient sky (zenith, horizon and ground colours
// along +y), or a latitude-longitude HDR map read from an OpenEXR file. Each gives its
// radiance in any direction and draws directions in proportion to it (times solid
// angle), with the density of the draw, so that next-event estimation can aim at a
// bright sun in a map and weigh itself against phase sampling (multiple importance
// sampling, render/volpath.cpp).
//
// The map's convention, as FELT's y is up: the top row looks along +y, the bottom row
// along -y, the centre column along -z, a quarter of the width right of it along +x
// (so a map seen from inside faces the default camera looking down -z). `rotation`
// turns the map about +y, counter-clockwise seen from above, in degrees.
#pragma once

#include <string>
#include <vector>

#include "math/vec3.h"

namespace felt {

class Environment {
 public:
  Environment() = default;  // black: no light from afar
  static Environment constant(const Vec3& radiance);
  // Linear in the direction's height y: horizon at y = 0, zenith at y = 1, ground at y = -1.
  static Environment gradient(const Vec3& zenith, const Vec3& horizon, const Vec3& ground);
  // The RGB channels of the EXR (half or float) times `strength`. felt::Error if the
  // file is missing, is not an EXR with R, G and B, holds a negative or non-finite
  // value, or is too large for memory.
  static Environment latlong(const std::string& path, float strength = 1, float rotation_degrees = 0);

  bool black() const { return kind_ == Kind::Black; }
  // The same radiance from every direction: phase sampling alone samples it as well as
  // anything can, so the integrator aims no shadow rays at it.
  bool uniform() const { return kind_ == Kind::Black || kind_ == Kind::Constant; }

  Vec3 radiance(const Vec3& direction) const;  // direction: unit, the way toward the sky

  struct Sample {
    Vec3 direction, radiance;
    float pdf = 0;  // per steradian; 0: nothing drawn (a black sky, or a draw at a pole)
  };
  // A direction drawn in proportion to (a piecewise-constant majorant of) luminance
  // times solid angle, from two uniform numbers in [0, 1).
  Sample sample(float u1, float u2) const;
  float pdf(const Vec3& direction) const;  // of sample() drawing `direction`

 private:
  enum class Kind { Black, Constant, Gradient, Map };
  void build_distribution(const std::vector<float>& weights);
  // Direction <-> map coordinates (u, v) in [0, 1]^2, v = 0 the top row.
  void to_uv(const Vec3& d, float* u, float* v) const;
  Vec3 from_uv(float u, float v) const;

  Kind kind_ = Kind::Black;
  Vec3 constant_, zenith_, horizon_, ground_;
  // The map (RGB, rows top to bottom) and its rotation about +y.
  int width_ = 0, height_ = 0;
  std::vector<float> rgb_;
  float cos_rot_ = 1, sin_rot_ = 0;
  // The sampling distribution over a cols_ x rows_ lattice of (u, v) cells: the
  // marginal over rows and the conditional over each row's cells, as cumulative sums.
  int cols_ = 0, rows_ = 0;
  std::vector<float> row_cdf_, cell_cdf_, cell_pdf_;  // cell_pdf_: the draw's density over (u, v)
};

}  // namespace felt
