// T_L, the transmissivity from a point toward a light (ch. 1.1, A.7): marched exactly
// from each point, or baked once per light into a grid that lit points then read. The
// grid holds the optical depth tau, read by Catmull-Rom and then exponentiated:
// interpolating T itself (convex in tau) makes a coarse grid's shadows too bright, 3.5%
// on the default scene at 64 cells, and trilinear tau too dark, 2.5%; Catmull-Rom tau
// is within 0.3% there at the same cost (bench/shadow_grid_accuracy.py).
#pragma once

#include <vector>

#include "grid/grid_data.h"
#include "render/empty_space.h"
#include "render/march_worker.h"
#include "render/render_settings.h"
#include "util/parallel.h"

namespace felt {

// Unit direction from p toward the light.
Vec3 toward_light(const Light& light, const Vec3& p);

// T_L toward `light` from n points by marching the density (midpoint rule, step
// shadow_step or the march step), skipping empty zones if `empty` is given.
void light_transmittance(MarchWorker& w, const Light& light, const RenderSettings& s, const EmptySpace* empty, size_t n,
                         const float* x, const float* y, const float* z, float* t_out);

// tau toward `light` from n points, as light_transmittance marches it (T = exp(-tau)).
void light_optical_depth(MarchWorker& w, const Light& light, const RenderSettings& s, const EmptySpace* empty, size_t n,
                         const float* x, const float* y, const float* z, float* tau_out);

// One tau grid per light over the shadow domain (the bounds by default), with cubic
// cells of 1/shadow_resolution of its longest side. With `empty`, only cells a lit
// point can read are marched (others keep tau = 0, unread).
std::vector<GridRef> bake_shadow_grids(const std::vector<Light>& lights, const RenderSettings& s,
                                       const EmptySpace* empty, PerThread<MarchWorker>& workers);

}  // namespace felt
