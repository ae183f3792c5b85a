// The geodesic tree's mirror images across the coordinate planes.
//
// The base icosahedron's vertices are the cyclic shifts of (0, +-1, +-phi) (icosahedron.cpp), so
// each coordinate plane reflects it onto itself, and midpoint subdivision commutes with the
// reflection (a sign flip is exact in floating point): every node's image is a node of the same
// depth, corner for corner. So a function on the leaves of a reflected configuration, a BRDF slice
// at a mirrored view, is the original function with its leaves permuted.
#pragma once

#include <cstdint>
#include <vector>

#include "format/basis/geodesic_tree.h"

namespace trillium::basis {

// mirror[t] is the leaf that holds the reflection of leaf t across the plane where coordinate
// `axis` (0, 1 or 2) is 0. An involution. Throws std::logic_error if the tree is not symmetric
// (it always is; the check guards the icosahedron's orientation).
std::vector<uint32_t> mirrored_leaves(const GeodesicTree& tree, int axis);

}  // namespace trillium::basis
