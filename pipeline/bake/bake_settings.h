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
  SliceQuadrature slice_quadrature;
  format::Encoding encoding = format::Encoding::kSnorm16;
  std::vector<int> band_edges;  // depth boundaries; empty: default_band_edges()
  parameterize::AtlasOptions atlas;
  int subdivision = -1;  // >= 0 replaces every mesh's level (--subdiv S)
  format::DracoSettings draco;
  int threads = 0;  // 0: all cores
  int shard_index = 0, shard_count = 1;

  // The stored functions' level: the bake level, or the dense budget's level.
  int stored_level() const { return visibility.stored_level(level); }
  // Bands of about equal size coarse to fine: {0, 2, 4, .., L} (a level-0 set has none).
  std::vector<int> bands() const;
  // Everything that changes the archive's bytes (threads and sharding excluded).
  nlohmann::json to_json() const;
};

}  // namespace trillium::pipeline
