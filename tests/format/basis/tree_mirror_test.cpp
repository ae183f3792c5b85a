// The geodesic tree's reflections across the coordinate planes: leaf permutations that hold
// every leaf's corners to the bit.
#include "format/basis/tree_mirror.h"

#include <cstdio>
#include <set>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "format/basis/projection.h"

namespace trillium::basis {
namespace {

TEST(TreeMirror, EveryPlaneIsASymmetryOfEveryLevel) {
  for (int level = 0; level <= 6; ++level) {
    const GeodesicTree& tree = GeodesicTree::at_level(level);
    for (int axis = 0; axis < 3; ++axis) {
      const std::vector<uint32_t> m = mirrored_leaves(tree, axis);
      ASSERT_EQ(m.size(), tree.leaf_count());
      std::set<uint32_t> images(m.begin(), m.end());
      EXPECT_EQ(images.size(), m.size()) << "a permutation: level " << level << " axis " << axis;
      for (uint32_t t = 0; t < m.size(); ++t) {
        ASSERT_EQ(m[m[t]], t) << "an involution: level " << level << " axis " << axis;
        // (The exact area, computed from the corners in another order: equal to rounding.)
        ASSERT_NEAR(tree.leaf_areas()[m[t]], tree.leaf_areas()[t], 1e-12 * tree.leaf_areas()[t]);
      }
    }
  }
}

// A function reflected across a plane has the reflected leaf means: the permutation is the
// basis's own, not only the leaves' shapes. A leaf's quadrature points are its image's reflected,
// to rounding (measured worst 2e-15 relative).
TEST(TreeMirror, ReflectedFunctionHasPermutedMeans) {
  const int level = 4;
  const GeodesicTree& tree = GeodesicTree::at_level(level);
  const glm::dvec3 c = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
  const auto f = [&](const glm::dvec3& w) { return std::exp(8.0 * glm::dot(w, c)); };
  const std::vector<double> means = project_leaf_means(tree, f, 8);
  for (int axis = 0; axis < 3; ++axis) {
    glm::dvec3 cr = c;
    cr[axis] = -cr[axis];
    const std::vector<double> reflected = project_leaf_means(
        tree, [&](const glm::dvec3& w) { return std::exp(8.0 * glm::dot(w, cr)); }, 8);
    const std::vector<uint32_t> m = mirrored_leaves(tree, axis);
    double worst = 0, spread = 0;
    for (uint32_t t = 0; t < m.size(); ++t) {
      worst = std::max(worst, std::abs(reflected[t] - means[m[t]]) / means[m[t]]);
      spread = std::max(spread, std::abs(reflected[t] - means[t]) / means[t]);
    }
    std::printf("[tree-mirror] axis %d: worst %.2e\n", axis, worst);
    EXPECT_LT(worst, 1e-12) << axis;
    EXPECT_GT(spread, 1.0) << "f must tell the planes apart: " << axis;
  }
}

TEST(TreeMirror, RefusesAnAxisOutsideXyz) {
  EXPECT_THROW(mirrored_leaves(GeodesicTree::at_level(1), 3), std::invalid_argument);
  EXPECT_THROW(mirrored_leaves(GeodesicTree::at_level(1), -1), std::invalid_argument);
}

}  // namespace
}  // namespace trillium::basis
