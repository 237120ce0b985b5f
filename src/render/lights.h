// T_L, the transmissivity from a point toward a light (ch. 1.1, A.7): marched exactly
// from each point, or baked once per light into a grid that lit points then read.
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

// One T_L grid per light over the shadow domain (the bounds by default), with cubic
// cells of 1/shadow_resolution of its longest side. With `empty`, only cells a lit
// point can read are marched (others keep T = 1, unread).
std::vector<GridRef> bake_shadow_grids(const std::vector<Light>& lights, const RenderSettings& s,
                                       const EmptySpace* empty, PerThread<MarchWorker>& workers);

}  // namespace felt
