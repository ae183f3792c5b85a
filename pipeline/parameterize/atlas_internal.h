// Assembly of an Atlas from packed charts (internal to parameterize/; shared by the mesh and the
// ground atlases).
#pragma once

#include <vector>

#include <tbb/task_arena.h>

#include "pipeline/parameterize/atlas.h"
#include "pipeline/parameterize/chart_layout.h"
#include "pipeline/parameterize/mesh_graph.h"

namespace trillium::pipeline::parameterize {

// Charts smaller than this many texels (projected area at the assumed scale) try to merge into a
// neighbour: below it the gutter (about one texel around the perimeter) costs more than a
// quarter of the chart.
inline constexpr double kMergeTexels = 256.0;

// Where a chart's footprint went: its crop [crop, crop + size) of the footprint bitmap, turned by
// `rotation` quarter turns (packer.h), lands with its (0, 0) at atlas texel (x, y).
struct ChartPlacement {
  int crop_x = 0, crop_y = 0, w = 0, h = 0;
  int x = 0, y = 0, rotation = 0;
};

// Fills everything but the density statistics: the split mesh, atlas uvs, frame tangents, charts,
// and the texel samples (owner face = the chart's face nearest to the texel centre in the chart
// plane, the lower index on ties; covered when that distance is 0). Throws std::logic_error if two
// charts claim one texel or a claimed texel falls outside the atlas (a packing bug).
Atlas assemble_atlas(const TriangleMesh& mesh, const std::vector<glm::vec3>& normals,
                     const MeshGraph& graph, const ChartLayout& layout, double s, int width,
                     int height, const std::vector<const Footprint*>& footprints,
                     const std::vector<ChartPlacement>& placements, tbb::task_arena& arena);

// density_min/max/ratio from the atlas uvs.
void measure_density(Atlas& atlas, const MeshGraph& graph);

// Throws std::invalid_argument "atlas options: ..." for an option out of range.
void validate_options(const AtlasOptions& options);

}  // namespace trillium::pipeline::parameterize
