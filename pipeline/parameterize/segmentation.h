// Chart segmentation (internal to parameterize/): see atlas.h for the properties every chart has.
//
// 1. Label each face with the closest of the six axis directions (so n·axis >= 1/sqrt 3), then
//    smooth the labels: a face takes a label two of its three neighbours agree on when that
//    direction is within the cone (n·axis >= cos_min). Scanned meshes have noisy normals; without
//    this every noisy face at a 45-degree boundary would start a chart.
// 2. Grow charts by breadth-first search from the most aligned unassigned face, through faces of
//    the same label that pass the chart test (below).
// 3. Merge: charts smaller than merge_area (projected, m^2), smallest first, move whole into a
//    neighbouring chart (longest shared boundary first) when every face is within that chart's
//    cone and passes its chart test; repeated until nothing merges.
// Chart test for a face f joining chart C (in C's plane): f overlaps no face of C (interiors), and
// every face of C within contact_margin of f is reached from f's vertex neighbours through faces
// of C whose bounding boxes come within contact_margin of f's (faces sharing a vertex being
// neighbours), or else lies within related_radius of f over the mesh (Dijkstra over face
// centroids, the same neighbours).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/parameterize/mesh_graph.h"

namespace trillium::pipeline::parameterize {

struct SegmentationParams {
  double cos_min = 1.0 / 1.9;   // the merge cone: 1 / max_density_ratio
  double contact_margin = 0.0;  // m; 0 disables the contact test
  double related_radius = 0.0;  // m
  double merge_area = 0.0;      // m^2 (projected)
};

struct Segmentation {
  std::vector<uint32_t> face_chart;  // per face, charts numbered by their lowest face
  std::vector<glm::dvec3> axis;      // per chart, unit
  std::vector<glm::dvec3> u, v;      // per chart: the plane's basis, u x v = axis
  uint32_t grown_charts = 0;         // before merging (for reports)
  uint32_t chart_count() const { return static_cast<uint32_t>(axis.size()); }
};

Segmentation segment(const MeshGraph& graph, const SegmentationParams& params);

}  // namespace trillium::pipeline::parameterize
