// A ray's walk through a lattice of zones (a 3D DDA), with jumps across cubes of zones
// known to be empty: the march's occupied spans (render/empty_space.cpp) and the
// trackers' majorant runs (render/majorants.cpp) both walk this way. Inline: it runs
// once per ray and zone crossed.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "math/vec3.h"

namespace felt {

struct ZoneDda {
  float qo[3], qd[3];  // zone coordinates along the ray: q(t) = qo + t qd (zone i spans [i, i + 1])
  float next[3];       // where the ray crosses into the next zone along each axis
  float delta[3];      // t from one crossing to the next along each axis
  int64_t cell[3];
  int step[3];

  // From the zone holding q(s0), clamped to the lattice's `zones`.
  void begin(const Vec3& o, const Vec3& d, float s0, const int64_t* zones) {
    for (int a = 0; a < 3; ++a) {
      qo[a] = o[a];
      qd[a] = d[a];
      cell[a] = std::clamp<int64_t>(int64_t(std::floor(qo[a] + s0 * qd[a])), 0, zones[a] - 1);
      step[a] = qd[a] > 0 ? 1 : (qd[a] < 0 ? -1 : 0);
      delta[a] = step[a] != 0 ? 1 / std::fabs(qd[a]) : INFINITY;
    }
    next_crossings();
  }
  void next_crossings() {
    for (int a = 0; a < 3; ++a)
      next[a] = step[a] > 0 ? (float(cell[a] + 1) - qo[a]) / qd[a]
                            : (step[a] < 0 ? (float(cell[a]) - qo[a]) / qd[a] : INFINITY);
  }
  // The axis whose face the ray meets first.
  int axis() const { return next[0] <= next[1] ? (next[0] <= next[2] ? 0 : 2) : (next[1] <= next[2] ? 1 : 2); }
  size_t zone(const int64_t* zones) const { return size_t((cell[2] * zones[1] + cell[1]) * zones[0] + cell[0]); }

  enum class Jump { Inside, Done, Left };
  // Every zone within r of `cell` is known empty: moves t to where the ray leaves that
  // cube and `cell` to the zone it enters. Done: the walk's end s1 comes first. Left:
  // rounding took the ray out of the lattice early (t is where).
  Jump jump(int64_t r, float& t, float s1, const int64_t* zones) {
    float out_t = INFINITY;
    int out_axis = 0;
    for (int a = 0; a < 3; ++a) {
      if (step[a] == 0) continue;
      const float face = float(step[a] > 0 ? cell[a] + r + 1 : cell[a] - r);
      const float cross = (face - qo[a]) / qd[a];
      if (cross < out_t) out_t = cross, out_axis = a;
    }
    const float exit = std::min(std::max(out_t, t), s1);
    if (exit >= s1) return Jump::Done;
    t = exit;
    for (int a = 0; a < 3; ++a) {
      if (a == out_axis) {
        cell[a] += step[a] * (r + 1);
      } else {
        const int64_t q = int64_t(std::floor(qo[a] + t * qd[a]));
        cell[a] = std::clamp(q, std::max<int64_t>(cell[a] - r, 0), std::min(cell[a] + r, zones[a] - 1));
      }
    }
    if (cell[out_axis] < 0 || cell[out_axis] >= zones[out_axis]) return Jump::Left;
    next_crossings();
    return Jump::Inside;
  }
};

}  // namespace felt
