// Per-pixel lookup of a lighting table's rotation grid (format/conventions/rotation_grid.h) in
// float, as the shaders do it (shaders/render/render_rotation.glsl mirrors this file line by
// line). RotationGrid computes the same lookups in double; tests/runtime/scene checks that both
// pick the same samples with weights within 1e-4 (away from the grids' singular sets).
//
// Tables (the light records of shaders/render/render_layout.h, vec4 each):
//   [0, 3 S)                 rotation of sample s: columns 3 s .. 3 s + 2 (xyz)
//   hopf-icosa only, depth D (tree of format/basis/geodesic_tree.h):
//   root_edges  + 3 r + k    c_k x c_(k+1) of root r (GeodesicTree's point-location normals)
//   inner       + 3 w + k    the middle child's edge normals of internal node w (wavelet id)
//   leaf_corners + t         the leaf's three vertex indices (as float bits in xyz)
//   vertex_frames + 3 v + j  the frame Q(v) of vertex v: (t, b, v) of rotation_grid.h
//
// Lookup of a rotation R (local -> map frame):
//   euler-zyz   (alpha, beta, gamma) from R as RotationGrid::interpolate does, with atan2f_poly;
//               trilinear over the cell: 8 samples, weights products of the three linear ones.
//   hopf-icosa  the axis R e_z is located in the depth-D tree (the same tests as
//               GeodesicTree::locate, in float), barycentric weights of its gnomonic projection
//               on the leaf, times linear weights in each corner vertex's own twist: 6 samples.
//   nearest     the candidate of `interpolate` with the largest trace(R_s^T R) (the smallest
//               rotation angle), the first one on ties, weight 1.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec4.hpp>

#include "format/conventions/rotation_grid.h"

namespace trillium::runtime {

struct RotationTables {
  conventions::RotationGrid::Kind kind = conventions::RotationGrid::Kind::kEulerZyz;
  std::array<uint32_t, 3> dims{};
  uint32_t samples = 0;
  std::vector<glm::vec4> records;
  uint32_t root_edges = 0, inner = 0, leaf_corners = 0, vertex_frames = 0;  // record offsets
};

RotationTables build_rotation_tables(const conventions::RotationGrid& grid);

struct RotationBlend {
  int count = 0;
  std::array<uint32_t, 8> sample{};
  std::array<float, 8> weight{};
};

// r: columns of the local -> map rotation.
RotationBlend rotation_lookup(const RotationTables& t, const glm::mat3& r, bool interpolate);

}  // namespace trillium::runtime
