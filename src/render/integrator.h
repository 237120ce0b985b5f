// The packet integrator: a tile's rays march together, step by step, so the density
// and colour fields are evaluated in batches (eqs. 1.1-1.4, A.22-A.25).
#pragma once

#include <array>
#include <optional>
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
  static constexpr int kTile = kTilePixels;  // tiles are kTile x kTile pixels

  // `shadow_grids` holds one T_L grid per light when shadows are gridded; `empty`, if
  // given, lets marches skip empty zones.
  PacketIntegrator(const Camera& camera, const std::vector<Light>& lights, const RenderSettings& settings,
                   const Tapes& tapes, const std::vector<GridRef>& shadow_grids, const EmptySpace* empty);

  // Marches the rays of tile (tx, ty) and writes their pixels.
  void shade_tile(MarchWorker& w, int tx, int ty, Image& img) const;

 private:
  // The lit points of the round's n points, with their optical depths.
  void select_lit_points(MarchWorker& w, size_t n) const;
  // The colour (emission plus lit scattering) at each lit point.
  void shade_lit_points(MarchWorker& w) const;
  // Adds the lit points to their rays' L and T.
  void accumulate(MarchWorker& w) const;

  const Camera& cam_;
  const std::vector<Light>& lights_;
  const RenderSettings& s_;
  const std::vector<GridRef>& shadow_grids_;
  const EmptySpace* empty_;
  StepSampler sampler_;
  std::optional<std::array<float, 6>> constant_colours_;  // emission, scattering
};

}  // namespace felt
