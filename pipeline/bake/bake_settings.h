// Everything `trillium bake` lets a user choose, with the defaults of the documented preset
// (README.md, "Choosing settings": picked from the speed/accuracy sweep).
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "format/container/coefficient_set.h"
#include "format/container/draco_codec.h"
#include "pipeline/parameterize/atlas.h"
#include "pipeline/quantize/coefficient_budget.h"
#include "pipeline/slices/slice_projection.h"
#include "pipeline/visibility/visibility_fill.h"

namespace trillium::pipeline {

// The finest view grid a bake slices (`--views`, the sweep's `views`, the all-frequency preset's
// sharp lobes): 4096 slices a lobe.
inline constexpr uint32_t kMaxViewsPerSide = 64;

struct BakeSettings {
  int level = 5;          // basis level the visibility is baked at (leaves)
  int rays_per_side = 2;  // m: m^2 stratified rays per leaf
  // V below the shading horizon, where rho is 0 (visibility_bake.h): 1 (no coefficients) or 0.
  VisibilityFill visibility_fill = VisibilityFill::kOneBelowShadingHorizon;
  Budget visibility{Budget::Kind::kKeep, 128, 0.01, 1};
  // BRDF slices keep what their own error target needs (they are few); for a dense visibility
  // budget they are dense at the same level.
  double brdf_error = 0.01;
  uint32_t view_resolution = 8;  // n x n view slices per view-dependent lobe
  // 0: every view-dependent lobe at view_resolution. Otherwise a GGX lobe too sharp for that grid
  // gets a finer one, up to this many views per side (views_for()).
  uint32_t sharp_view_resolution = 0;
  SliceQuadrature slice_quadrature;
  format::Encoding encoding = format::Encoding::kSnorm16;
  std::vector<int> band_edges;  // depth boundaries; empty: default_band_edges()
  parameterize::AtlasOptions atlas;
  int subdivision = -1;  // >= 0 replaces every mesh's level (--subdiv S)
  format::DracoSettings draco;
  int threads = 0;  // 0: all cores
  int shard_index = 0, shard_count = 1;

  // The view grid of `lobe` (1 for a view-independent one). Where V occludes, the runtime blends
  // the four slices around a view, and their lobes peak at the four grid views' mirror
  // directions, 2 x 180 / (n - 1) degrees apart across the grid. A blend keeps a lobe's shape
  // while that spacing is no wider than the lobe's half width at half maximum (a GGX lobe's
  // reflected directions: 2 x 0.6436 alpha radians, alpha = roughness^2), so a GGX lobe gets
  // n = 1 + ceil(2 pi / (1.287 alpha)) views, clamped to [view_resolution,
  // sharp_view_resolution]: 56 at roughness 0.3, 32 at 0.4 (docs/glossy.md).
  uint32_t views_for(const LobeModel& lobe) const;
  // The quadrature of each slice of a lobe with `views` per side: slice_quadrature, with its
  // importance samples thinned on a grid finer than view_resolution so that the lobe's slices
  // cost what the base grid's do (n^2 s^2 held). Measured on a roughness-0.3 floor at 64 views:
  // 256^2 samples a slice gave the same image as 512^2 (docs/glossy.md).
  SliceQuadrature quadrature_for(uint32_t views) const;

  // The stored functions' level: the bake level, or the dense budget's level.
  int stored_level() const { return visibility.stored_level(level); }
  // Bands of about equal size coarse to fine: {0, 2, 4, .., L} (a level-0 set has none).
  std::vector<int> bands() const;
  // Everything that changes the archive's bytes (threads and sharding excluded).
  nlohmann::json to_json() const;
};

}  // namespace trillium::pipeline
