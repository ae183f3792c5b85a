#include "format/basis/tree_mirror.h"

#include <stdexcept>
#include <string>

namespace trillium::basis {
namespace {

glm::dvec3 reflected(glm::dvec3 d, int axis) {
  d[axis] = -d[axis];
  return d;
}

// Whether node b's corners are node a's reflected, in any order, to the bit.
bool corners_reflect(const GeodesicTree& tree, uint32_t a, uint32_t b, int axis) {
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 r = reflected(tree.corner(a, k), axis);
    bool found = false;
    for (int m = 0; m < 3; ++m) found = found || tree.corner(b, m) == r;
    if (!found) return false;
  }
  return true;
}

}  // namespace

std::vector<uint32_t> mirrored_leaves(const GeodesicTree& tree, int axis) {
  if (axis < 0 || axis > 2) throw std::invalid_argument("mirror axis must be 0, 1 or 2");
  std::vector<uint32_t> mirror(tree.leaf_count());
  for (uint32_t t = 0; t < tree.leaf_count(); ++t) {
    const uint32_t node = tree.leaf_node(t);
    // The centre lies well inside its leaf, so its image locates the image leaf robustly.
    mirror[t] = tree.locate_leaf(reflected(tree.centre(node), axis));
    if (mirror[t] == kInvalidNode || !corners_reflect(tree, node, tree.leaf_node(mirror[t]), axis))
      throw std::logic_error("geodesic tree is not symmetric across plane " + std::to_string(axis) +
                             " at leaf " + std::to_string(t));
  }
  return mirror;
}

}  // namespace trillium::basis
