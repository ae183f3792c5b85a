#include "pipeline/bake/bake_settings.h"

#include <algorithm>
#include <cmath>
#include <numbers>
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
  nlohmann::json j = {{"level", level},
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
  // Only where it is set, so that archives baked without it keep their bytes.
  if (sharp_view_resolution > 0) j["sharp_view_resolution"] = sharp_view_resolution;
  return j;
}

uint32_t BakeSettings::views_for(const LobeModel& lobe) const {
  if (!lobe.view_dependent()) return 1;
  if (sharp_view_resolution <= view_resolution || !lobe.has_ggx_term()) return view_resolution;
  const double alpha = std::max(lobe.roughness() * lobe.roughness(), 1e-6);
  const double wanted = 1.0 + std::ceil(2.0 * std::numbers::pi / (1.287 * alpha));
  return static_cast<uint32_t>(
      std::clamp(wanted, double(view_resolution), double(sharp_view_resolution)));
}

SliceQuadrature BakeSettings::quadrature_for(uint32_t views) const {
  SliceQuadrature q = slice_quadrature;
  if (views > view_resolution)
    q.samples_per_side = std::max(1, int(int64_t(q.samples_per_side) * view_resolution / views));
  return q;
}

}  // namespace trillium::pipeline
