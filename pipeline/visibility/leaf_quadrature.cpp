#include "pipeline/visibility/leaf_quadrature.h"

#include <stdexcept>

#include "format/basis/projection.h"

namespace trillium::pipeline {

LeafQuadrature make_leaf_quadrature(int level, int m) {
  if (m < 1 || m > 64) throw std::invalid_argument("rays per leaf side must be in 1..64");
  const basis::GeodesicTree& tree = basis::GeodesicTree::at_level(level);
  LeafQuadrature q;
  q.level = level;
  q.samples_per_side = m;
  q.directions.reserve(size_t(tree.leaf_count()) * m * m);
  q.weights.reserve(q.directions.capacity());
  q.corners.reserve(size_t(tree.leaf_count()) * 3);
  for (uint32_t t = 0; t < tree.leaf_count(); ++t) {
    const uint32_t node = tree.leaf_node(t);
    basis::for_each_quadrature_point(tree, node, m, [&](const glm::dvec3& d, double w) {
      q.directions.emplace_back(d);
      q.weights.push_back(static_cast<float>(w));
    });
    for (int k = 0; k < 3; ++k) q.corners.emplace_back(tree.corner(node, k));
  }
  return q;
}

}  // namespace trillium::pipeline
