// Charts laid out in their planes, and their texel footprints at a scale (internal to
// parameterize/).
//
// Layout: every chart's vertices are split off (one copy per (input vertex, chart), ordered by
// that pair), projected onto the chart plane and turned so that the chart's minimum-area
// bounding rectangle (rotating calipers over the convex hull) is axis-aligned, its longer side
// along x, with the lower-left corner at the origin (metres).
//
// Raster: at scale s (texels per metre) a chart's local texel coordinates are
// q = s * local + (kPad, kPad), and its bitmap spans [0, w) x [0, h) with
// w = ceil(s * size.x) + 2 kPad. A texel is claimed when the square of half-side kReach around its
// centre meets a face (atlas.h); integer translations and quarter turns of the bitmap move the
// claimed set with it, so the packer can place the bitmap anywhere on the texel grid.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/import/triangle_mesh.h"
#include "pipeline/parameterize/geometry2d.h"
#include "pipeline/parameterize/mesh_graph.h"
#include "pipeline/parameterize/segmentation.h"

namespace trillium::pipeline::parameterize {

inline constexpr double kPad = 2.0;
// 1 texel plus the 8-bit sub-texel precision of GPU filtering.
inline constexpr double kReach = 1.0 + 1.0 / 256.0;

struct ChartLayout {
  // Per chart.
  std::vector<glm::dvec3> axis, tangent;      // tangent: the frame tangent reference
  std::vector<glm::dvec2> size;               // of the bounding rectangle, metres
  std::vector<uint32_t> face_offsets, faces;  // CSR: the faces of each chart, increasing
  // Per split vertex.
  std::vector<uint32_t> source_vertex, vertex_chart;
  std::vector<glm::dvec2> local;  // metres, in [0, size]
  // Per face: its three split vertices.
  std::vector<std::array<uint32_t, 3>> face_vertices;
  double max_tangent_alignment = 0.0;  // max |tangent · vertex normal| over all vertices

  uint32_t chart_count() const { return static_cast<uint32_t>(axis.size()); }
  size_t chart_face_count(uint32_t c) const { return face_offsets[c + 1] - face_offsets[c]; }
};

// normals: the mesh's unit vertex normals (the shading normals the frame tangent must avoid).
ChartLayout layout_charts(const MeshGraph& graph, const Segmentation& seg,
                          const std::vector<glm::vec3>& normals);

// The chart's face f (global index) in local texel coordinates at scale s.
Tri2 face_in_texels(const ChartLayout& layout, uint32_t face, double s);

struct Footprint {
  int w = 0, h = 0;
  std::vector<uint8_t> bits;  // w * h, row-major, 1 = claimed
  bool at(int x, int y) const { return bits[static_cast<size_t>(y) * w + x] != 0; }
};

Footprint rasterize_footprint(const ChartLayout& layout, uint32_t chart, double s);

}  // namespace trillium::pipeline::parameterize
