#include "pipeline/parameterize/atlas.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/task_arena.h>
#include <glm/geometric.hpp>

#include "pipeline/parameterize/atlas_internal.h"
#include "pipeline/parameterize/chart_layout.h"
#include "pipeline/parameterize/fit.h"
#include "pipeline/parameterize/mesh_graph.h"
#include "pipeline/parameterize/segmentation.h"

namespace trillium::pipeline::parameterize {

std::string AtlasStats::summary(const std::string& name) const {
  return fmt::format(
      "{}: {} charts, utilization {:.1f}% (claimed {:.1f}%, gutter {:.1f}% of baked texels), "
      "density {:.4g}..{:.4g} texels/m (ratio {:.3f}), {} of {} faces hold a texel centre, "
      "{:.2f} s",
      name, charts, 100.0 * utilization, 100.0 * claimed,
      100.0 * gutter_texels / std::max<double>(1.0, covered_texels + gutter_texels), density_min,
      density_max, density_ratio, faces_with_covered_texel, faces, seconds);
}

void validate_options(const AtlasOptions& o) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("atlas options: " + what);
  };
  if (!(o.max_density_ratio >= 1.0 && o.max_density_ratio <= 2.0))
    fail(fmt::format("max_density_ratio {} outside [1, 2]", o.max_density_ratio));
  if (!(o.texels_per_metre >= 0.0) || !std::isfinite(o.texels_per_metre))
    fail(fmt::format("texels_per_metre {} must be finite and >= 0", o.texels_per_metre));
  if (o.texels_per_metre == 0.0 && (o.resolution < 8 || o.resolution > 65536))
    fail(fmt::format("resolution {} outside 8..65536", o.resolution));
  if (o.max_resolution < 8 || o.max_resolution > 65536)
    fail(fmt::format("max_resolution {} outside 8..65536", o.max_resolution));
  if (!(o.contact_margin_texels >= 0.0) || !std::isfinite(o.contact_margin_texels))
    fail(fmt::format("contact_margin_texels {} must be finite and >= 0", o.contact_margin_texels));
  if (!(o.ground_extent > 0.0) || !std::isfinite(o.ground_extent))
    fail(fmt::format("ground_extent {} must be finite and > 0", o.ground_extent));
  if (o.ground_resolution < 0 || o.ground_resolution > 65536)
    fail(fmt::format("ground_resolution {} outside 0..65536", o.ground_resolution));
  if (o.threads < 0) fail(fmt::format("threads {} < 0", o.threads));
}

Atlas build_atlas(const TriangleMesh& mesh, const AtlasOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  validate_options(options);
  const MeshGraph g = build_mesh_graph(mesh);
  std::vector<glm::vec3> normals = mesh.normals;
  if (normals.size() != mesh.vertex_count()) {
    // The TriangleMesh contract has normals; make area-weighted ones if they are missing.
    normals.assign(mesh.vertex_count(), glm::vec3(0.0f));
    for (size_t f = 0; f < g.face_count(); ++f)
      for (uint32_t v : g.corners[f]) normals[v] += glm::vec3(g.normal[f] * g.area[f]);
    for (glm::vec3& n : normals) n = glm::length(n) > 0.0f ? glm::normalize(n) : glm::vec3(0, 1, 0);
  }

  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);

  double total_area = 0.0;
  for (double a : g.area) total_area += a;
  // Texel size the segmentation assumes (its contact margin and merge threshold are in texels):
  // exact with a density target; otherwise from the resolution at an assumed 45% utilization of
  // the projected area (about 0.8 of the area), corrected after packing if the texels came out
  // larger.
  const bool by_density = options.texels_per_metre > 0.0;
  double h_assumed =
      by_density ? 1.0 / options.texels_per_metre
                 : std::sqrt(0.8 * total_area /
                             (0.45 * options.resolution * static_cast<double>(options.resolution)));
  Segmentation seg;
  ChartLayout L;
  Fit fit;
  int passes = 0, attempts = 0;
  for (;;) {
    ++passes;
    SegmentationParams sp;
    sp.cos_min = 1.0 / options.max_density_ratio;
    sp.contact_margin = options.contact_margin_texels * h_assumed;
    sp.related_radius = 2.0 * sp.contact_margin;
    sp.merge_area = kMergeTexels * h_assumed * h_assumed;
    seg = segment(g, sp);
    L = layout_charts(g, seg, normals);
    double projected = 0.0;
    for (size_t f = 0; f < g.face_count(); ++f)
      projected += g.area[f] * glm::dot(g.normal[f], seg.axis[seg.face_chart[f]]);
    if (by_density) {
      fit = fit_density(L, arena, mesh.name, options.texels_per_metre, projected,
                        options.max_resolution);
      attempts += fit.attempts;
      break;
    }
    fit = fit_resolution(L, arena, mesh.name, projected, options.resolution);
    attempts += fit.attempts;
    const double h = 1.0 / fit.s;
    if (h <= h_assumed * 1.0001 || passes == 3) break;
    h_assumed = h * 1.05;
  }

  std::vector<const Footprint*> footprints(L.chart_count());
  std::vector<ChartPlacement> placements(L.chart_count());
  for (uint32_t c = 0; c < L.chart_count(); ++c) {
    const Raster& r = fit.rasters[c];
    footprints[c] = &r.fp;
    placements[c] = {r.crop_x,
                     r.crop_y,
                     r.item.w,
                     r.item.h,
                     fit.placements[c].x,
                     fit.placements[c].y,
                     fit.placements[c].rotation};
  }
  Atlas atlas = assemble_atlas(mesh, normals, g, L, fit.s, fit.width, fit.height, footprints,
                               placements, arena);
  measure_density(atlas, g);
  atlas.stats.segmentation_passes = passes;
  atlas.stats.packing_attempts = attempts;
  atlas.stats.max_tangent_alignment = L.max_tangent_alignment;
  atlas.stats.contact_margin_texels = options.contact_margin_texels * h_assumed * fit.s;
  atlas.stats.grown_charts = seg.grown_charts;
  atlas.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return atlas;
}

}  // namespace trillium::pipeline::parameterize
