// The packet integrator: a tile's rays march together, step by step, so the density
// and colour fields are evaluated in batches (eqs. 1.1-1.4, A.22-A.25).
#pragma once

#include <vector>

#include "grid/grid_data.h"
#include "render/camera.h"
#include "render/empty_space.h"
#include "render/image.h"
#include "render/march_worker.h"
#include "render/render_settings.h"
#include "render/step_sampling.h"

namespace felt {

class PacketIntegrator {
 public:
  static constexpr int kTile = 16;  // tiles are kTile x kTile pixels

  // `shadow_grids` holds one T_L grid per light when shadows are gridded; `empty`, if
  // given, lets marches skip empty blocks.
  PacketIntegrator(const Camera& camera, const std::vector<Light>& lights, const RenderSettings& settings,
                   const std::vector<GridRef>& shadow_grids, const EmptySpace* empty);

  // Marches the rays of tile (tx, ty) and writes their pixels.
  void shade_tile(MarchWorker& w, int tx, int ty, Image& img) const;

 private:
  const Camera& cam_;
  const std::vector<Light>& lights_;
  const RenderSettings& s_;
  const std::vector<GridRef>& shadow_grids_;
  const EmptySpace* empty_;
  StepSampler sampler_;
};

}  // namespace felt
