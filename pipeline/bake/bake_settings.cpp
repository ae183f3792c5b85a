#include "pipeline/bake/bake_settings.h"

#include <string>

#include "format/container/coefficient_set.h"

namespace trillium::pipeline {

std::vector<int> BakeSettings::bands() const {
  const int l = stored_level();
  if (!band_edges.empty()) return band_edges;
  std::vector<int> edges;
  // Level 0 has no wavelets: the single edge {0} (format/container/coefficient_set.h). An empty
  // list made every level-0 bake fail with "band edges must start at 0" (issue 7).
  if (l == 0) return {0};
  for (int d = 0; d < l; d += 2) edges.push_back(d);
  edges.push_back(l);
  return edges;
}

nlohmann::json BakeSettings::to_json() const {
  nlohmann::json budget;
  switch (visibility.kind) {
    case Budget::Kind::kKeep:
      budget = {{"kind", "keep"}, {"nodes", visibility.keep}};
      break;
    case Budget::Kind::kError:
      budget = {{"kind", "error"}, {"relative_l2", visibility.error}};
      break;
    case Budget::Kind::kDense:
      budget = {{"kind", "dense"}, {"level", visibility.dense_level}};
      break;
  }
  return {{"level", level},
          {"rays_per_leaf", rays_per_side * rays_per_side},
          {"visibility_below_horizon",
           visibility_fill == VisibilityFill::kOneBelowShadingHorizon ? "one" : "zero"},
          {"visibility_budget", budget},
          {"brdf_error", brdf_error},
          {"view_resolution", view_resolution},
          {"slice_quadrature",
           {{"points_per_side", slice_quadrature.points_per_side},
            {"samples_per_side", slice_quadrature.samples_per_side}}},
          {"encoding", std::string(format::encoding_name(encoding))},
          {"bands", bands()},
          {"atlas",
           {{"resolution", atlas.resolution},
            {"texels_per_metre", atlas.texels_per_metre},
            {"max_density_ratio", atlas.max_density_ratio},
            {"ground_extent", atlas.ground_extent},
            {"ground_resolution", atlas.ground_resolution}}},
          {"subdivision", subdivision}};
}

}  // namespace trillium::pipeline
