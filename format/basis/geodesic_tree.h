// The icosahedral geodesic hierarchy: vertices, nodes, exact areas and point location.
//
// Data layout (all arrays indexed by node id, depth-first pre-order, see tree_shape.h):
//   corners_[n]  three vertex indices, counter-clockwise seen from outside
//   area_[n]     exact spherical area (steradians)
//   depth_[n]    0 for the 20 roots ... D for the leaves
// and vertices_[v], the unique vertices (12 at depth 0, 10 * 4^D + 2 at depth D).
//
// Subdivision of a node (a, b, c) with edge midpoints m_ab, m_bc, m_ca (normalize(a + b) etc.,
// computed in long double from the exact parents, so every vertex is its exact position rounded
// once to double):
//   child 0 = (a, m_ab, m_ca)   child 1 = (m_ab, b, m_bc)   child 2 = (m_ca, m_bc, c)
//   child 3 = (m_bc, m_ca, m_ab)   (the middle one; its corner k faces the parent's corner k)
// The midpoints lie on the parent's great-circle edges, so the four children tile it exactly.
//
// Point location descends from the roots; within a node, a direction goes to corner child k
// when it lies strictly outside the middle child across the edge facing corner k, and to the
// middle child otherwise (ties included). A direction therefore lands in exactly one node at each
// depth, the same one every time, wherever it lies (vertices and edges included).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "format/basis/tree_shape.h"

namespace trillium::basis {

inline constexpr uint32_t kInvalidNode = 0xffffffffu;

class GeodesicTree {
 public:
  // Builds the tree down to `depth` leaves (0..kMaxLevel). Level 7 takes about 0.3 s.
  explicit GeodesicTree(int depth);

  // Shared, lazily built trees (thread-safe); use these instead of building your own.
  static const GeodesicTree& at_level(int depth);

  const TreeShape& shape() const { return shape_; }
  int depth() const { return shape_.depth; }
  uint32_t node_count() const { return shape_.node_count(); }
  uint32_t leaf_count() const { return shape_.leaf_count(); }
  uint32_t vertex_count() const { return static_cast<uint32_t>(vertices_.size()); }

  const glm::dvec3& vertex(uint32_t v) const { return vertices_[v]; }
  const std::array<uint32_t, 3>& corners(uint32_t node) const { return corners_[node]; }
  glm::dvec3 corner(uint32_t node, int k) const { return vertices_[corners_[node][k]]; }
  double area(uint32_t node) const { return area_[node]; }
  int node_depth(uint32_t node) const { return depth_[node]; }
  uint32_t child(uint32_t node, int c) const { return shape_.child_id(node, depth_[node], c); }
  // Direction of the normalised vertex sum (a point inside the triangle; not the area centroid).
  glm::dvec3 centre(uint32_t node) const;

  // Leaf index <-> node id.
  uint32_t leaf_node(uint32_t leaf) const { return leaf_nodes_[leaf]; }
  uint32_t leaf_index(uint32_t node) const;  // node must be a leaf
  std::span<const uint32_t> leaf_nodes() const { return leaf_nodes_; }
  // Area of every leaf, by leaf index.
  std::span<const double> leaf_areas() const { return leaf_areas_; }

  // The node at `level` (0..depth) that contains direction d. d need not be normalised; any
  // finite non-zero vector works, denormals included. Returns kInvalidNode for zero or non-finite
  // input. O(level).
  uint32_t locate(const glm::dvec3& d, int level) const;
  // Leaf index containing d, or kInvalidNode.
  uint32_t locate_leaf(const glm::dvec3& d) const;

  // The planes locate() tests (layout below), for renderers that locate directions themselves:
  // root r's edge k (k = 0..2), and the middle-child edge facing corner k of internal node w
  // (by wavelet id, w < internal count).
  const glm::dvec3& root_edge_normal(int r, int k) const { return root_edge_normals_[r][k]; }
  const glm::dvec3& inner_normal(uint32_t w, int k) const { return inner_normals_[w][k]; }

 private:
  TreeShape shape_;
  std::vector<glm::dvec3> vertices_;
  std::vector<std::array<uint32_t, 3>> corners_;
  std::vector<double> area_;
  std::vector<uint8_t> depth_;
  std::vector<uint32_t> leaf_nodes_;
  std::vector<double> leaf_areas_;
  // Point location tables: normals of the planes through the origin and each edge, so an
  // orientation test is one dot product. root_edge_normals_[r][k] = c_k x c_(k+1) of root r;
  // inner_normals_[w] (by wavelet id: internal nodes only) = the middle child's edges
  // (m_ca x m_ab, m_ab x m_bc, m_bc x m_ca), facing corners 0, 1, 2.
  std::array<std::array<glm::dvec3, 3>, kRootCount> root_edge_normals_{};
  std::vector<std::array<glm::dvec3, 3>> inner_normals_;

  template <class Visit>
  uint32_t descend(const glm::dvec3& d, int level, int* root, Visit&& visit) const;
};

}  // namespace trillium::basis
