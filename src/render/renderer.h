// The ray-march volume renderer of ch. 1.1 and appendix A: set-up and tiles. The parts,
// after pbrt: ray_box (where marches run), step_sampling (where a step's points lie),
// lights (T_L: exact marches and the shadow bake), integrator (the packet march).
#pragma once

#include <vector>

#include "render/camera.h"
#include "render/image.h"
#include "render/ray_box.h"
#include "render/render_settings.h"

namespace felt {

// Renders premultiplied RGBA: RGB the accumulated light, A = 1 - T. Bit-identical for
// any thread count. Throws felt::Error for bad settings.
Image render(const Camera& camera, const RenderInputs& inputs, const std::vector<Light>& lights,
             const RenderSettings& settings, RenderStats* stats = nullptr);

}  // namespace felt
