// The ray directions of the visibility bake at one basis level, in the local frame: for every
// leaf, the m x m stratified quadrature points of format/basis/projection.h (composite centroid
// rule, m^2 sub-triangles per leaf) with their normalised weights. A leaf's visible fraction is
// then sum_k w_k V(d_k): the same quadrature the basis projection states, so a constant
// visibility projects exactly onto the roots.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace trillium::pipeline {

struct LeafQuadrature {
  int level = 0;
  int samples_per_side = 1;  // m: m^2 rays per leaf
  // Ray k of leaf t is entry t * m^2 + k.
  std::vector<glm::vec3> directions;
  std::vector<float> weights;
  // The leaf's corners (to skip leaves entirely below the horizon).
  std::vector<glm::vec3> corners;  // 3 per leaf

  uint32_t leaf_count() const { return static_cast<uint32_t>(corners.size() / 3); }
  int rays_per_leaf() const { return samples_per_side * samples_per_side; }
};

LeafQuadrature make_leaf_quadrature(int level, int samples_per_side);

}  // namespace trillium::pipeline
